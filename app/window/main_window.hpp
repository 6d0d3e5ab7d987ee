#pragma once

#include "engine/rehearsal.hpp"
#include "engine/session.hpp"
#include "engine/session_document.hpp"
#include "engine/transport.hpp"
#include "robot/keyboard_geometry.hpp"
#include "robot/robot_model.hpp"
#include "window/instance_surface.hpp"
#include "window/recent_sessions.hpp"

#include <QMainWindow>
#include <QString>
#include <QStringList>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

QT_BEGIN_NAMESPACE
class QAction;
class QDialog;
class QLabel;
class QMenu;
class QTimer;
class QVBoxLayout;
QT_END_NAMESPACE

namespace duet::ui {
class CalibrationEditor;
class ChordLane;
class MeterPanel;
class PianoRollView;
class PluginStrip;
class RobotPanel;
} // namespace duet::ui

namespace duet::window {

/// How the window opens sessions.
struct WindowOptions {
    /// How each session is opened (the JACK server, the LV2 path, helper client names); its
    /// base_dir is replaced by the session file's folder.
    engine::RehearsalOptions rehearsal;
    /// The arm drawn in the robot panel (resources/robot/ur5.urdf).
    std::filesystem::path urdf;
    /// Under a session manager (NSM): no New, Open or Save As; the manager says where to save.
    bool session_managed = false;
    /// Where the recent sessions are kept (QSettings organisation and application names).
    QString settings_organisation = QStringLiteral("Duet");
    QString settings_application = QStringLiteral("Duet");
};

/// The rehearsal window: a rack with a strip per plugin (controls from its ports, presets), the
/// chord lane, a live piano roll of both voices, the meters, the robot panel with its emergency
/// stop, a transport (play and stop the built-in player, reset the phrase, record and export the
/// take) and the File menu (new, demo, open, recent, save, save as, quit, with a prompt for
/// unsaved changes).
///
/// It shows the open session through an engine::SessionDocument (opening with fallback, what
/// counts as saved, the edits), whose Supervisor keeps it across the server: when the JACK server
/// goes away, the window says so, empties the rack and waits; when the server returns the session
/// is reopened as it was and the window fills again. A timer (kRefreshMs) refreshes every widget
/// from the plugins' published values (lock-free: atomics and rings drained here, nothing waits on
/// the audio thread) and checks the server every kSuperviseEvery ticks.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    static constexpr int kRefreshMs = 33;
    static constexpr int kSuperviseEvery = 3;
    /// Seconds the piano roll shows.
    static constexpr double kPianoRollSeconds = 12.0;

    /// What the unsaved-changes prompt answered.
    enum class UnsavedChoice { save, discard, cancel };
    using UnsavedPrompt = std::function<UnsavedChoice(const QString& question)>;

    explicit MainWindow(WindowOptions options, QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Opens `session` in place of the open one; `file` is where it came from (empty: a new,
    /// unsaved session). The open session is closed first (the clients' names are the same);
    /// when the new one fails to open, the old one is opened again and the error returned.
    /// Returns an empty string on success.
    QString open_session(const engine::Session& session, const std::filesystem::path& file = {});
    /// Reads and opens a session file. A file that cannot be read or validated changes nothing
    /// (the open session stays as it was); the error is returned.
    QString open_file(const std::filesystem::path& file);
    /// Saves the session as it is now to `file` (atomically) and makes it the current file.
    QString save_to(const std::filesystem::path& file);
    /// Closes the session (the rack empties).
    void close_session();

    /// The open rehearsal; null while none is open or the server is away.
    engine::Rehearsal* rehearsal();
    engine::Transport* transport() { return transport_.get(); }
    /// The session file (empty for a new session).
    const std::filesystem::path& current_file() const { return document_.file(); }
    /// Whether the session differs from what was last opened or saved (plugins' controls and
    /// state, connections, settings), as of the last check (about once a second).
    bool dirty() const { return document_.dirty(); }
    /// Checks dirty() now. The comparison starts a second after opening (the server's graph takes
    /// the session's connections asynchronously): the first check after that takes the baseline.
    void check_dirty();
    /// What the meter panel says it measures, from the arm's side of the patch.
    static QString partner_text(const engine::ArmLinkState& state);

    /// The robot's keyboard calibration, as its plugin's state holds it; nullopt without a robot
    /// (or while the server is away).
    std::optional<robot::KeyboardCalibration> keyboard_calibration();
    /// Gives the robot plugin a new keyboard calibration (its arm restarts with it); it is kept
    /// in the plugin's state, so in the session. Returns an empty string or the error.
    QString apply_calibration(const robot::KeyboardCalibration& calibration);
    /// Opens the calibration editor on the robot's calibration (window-modal; OK applies it, the
    /// arm's current pose can be taken as the reference); nullptr without a robot.
    ui::CalibrationEditor* open_calibration_editor();

    /// Gives the built-in player new settings (engine::PlayerSettings: on or off, the melody,
    /// drift and jitter): the session is reopened with them, everything else as it is now, and
    /// is then unsaved. Returns an empty string or the error (the session then stays as it was).
    QString set_player(const engine::PlayerSettings& player);
    /// Adds an instance of the installed LV2 plugin `uri` (an instrument, an effect) to the
    /// session, as its own JACK client named after the plugin; removes the session's plugin
    /// `index` (and its connections). Both reopen the session, everything else as it is now, and
    /// leave it unsaved. Return an empty string or the error (the session then stays as it was).
    QString add_plugin(const std::string& uri);
    QString remove_plugin(std::size_t index);
    /// Opens the dialog listing the installed plugins (window-modal; OK adds the chosen one).
    QDialog* open_add_plugin_dialog();

    /// Opens the player dialog (window-modal; OK applies it).
    QDialog* open_player_dialog();

    /// The widgets, for tests and screenshots.
    const std::vector<ui::PluginStrip*>& strips() const { return strips_; }
    ui::ChordLane* chord_lane() const { return chord_lane_; }
    ui::MeterPanel* meter_panel() const { return meter_panel_; }
    ui::PianoRollView* piano_roll() const { return piano_roll_; }
    ui::RobotPanel* robot_panel() const { return robot_panel_; }
    QString status_text() const;
    QAction* play_action() const { return play_; }
    QAction* stop_action() const { return stop_; }
    QAction* reset_action() const { return reset_; }
    QAction* record_action() const { return record_; }
    QAction* export_action() const { return export_; }
    QAction* player_action() const { return player_; }
    QAction* add_plugin_action() const { return add_plugin_; }
    QAction* save_action() const { return save_; }
    QAction* save_as_action() const { return save_as_; }
    QAction* open_action() const { return open_; }
    QAction* new_action() const { return new_; }
    const RecentSessions& recent() const { return recent_; }
    const WindowOptions& options() const { return options_; }

    /// Replaces the unsaved-changes prompt (a QMessageBox) — for tests.
    void set_unsaved_prompt(UnsavedPrompt prompt) { prompt_ = std::move(prompt); }
    /// Asks what to do with unsaved changes (when dirty) and does it; false when the user
    /// cancelled.
    bool settle_unsaved_changes();

public slots:
    /// One timer tick: widgets, transport, and every kSuperviseEvery ticks the server.
    void tick();
    /// Exports the take into `dir` (MIDI, JSON, WAV); returns an empty string or the error.
    QString export_take_to(const QString& dir);

signals:
    /// The session was opened, reopened after the server returned, or closed.
    void session_changed();
    /// The server went away (with why) or came back.
    void server_lost(const QString& reason);
    void server_restored();

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void refresh_all();
    /// Gives the robot panel the MIDI outputs a real piano may be on, when they changed.
    void offer_piano_ports();
    void build_menus();
    void build_transport();
    void build_layout();
    void bind();   ///< makes surfaces and strips for the open rehearsal
    void unbind(); ///< drops them (before the rehearsal goes)
    void update_actions();
    /// Makes `change` to the document (the widgets let go of the session first, and take the
    /// session that is then open); returns its error, or an empty string.
    QString edit(const std::function<void(engine::SessionDocument&)>& change);
    /// Drops the widgets' hold on the open session (before it closes or reopens).
    void close_widgets();
    void refill_remove_menu();
    void update_title();
    void show_status(const QString& text);
    void refill_recent_menu();

    void on_new();
    void on_demo();
    void on_open();
    bool on_save();
    bool on_save_as();
    void on_export();
    void on_record(bool on);

    WindowOptions options_;
    robot::RobotModel arm_model_;
    engine::SessionDocument document_;
    std::unique_ptr<engine::Transport> transport_;
    std::vector<std::unique_ptr<InstanceSurface>> surfaces_;
    long ticks_ = 0;
    QStringList offered_piano_ports_; ///< as last given to the robot panel
    std::string offered_piano_port_;
    QString status_;
    UnsavedPrompt prompt_;
    RecentSessions recent_;

    QTimer* timer_ = nullptr;
    QVBoxLayout* rack_layout_ = nullptr;
    std::vector<ui::PluginStrip*> strips_;
    ui::ChordLane* chord_lane_ = nullptr;
    ui::MeterPanel* meter_panel_ = nullptr;
    /// The meter's per-bar time gaps of the take shown (bar number → ms), from its messages, and
    /// how many of the rehearsal's meter messages have been read into them.
    std::map<std::int64_t, double> bar_gaps_;
    std::uint64_t meter_messages_read_ = 0;
    /// Reads the meter's new messages into the chart.
    void show_meter_bars();
    /// Shows the accompanist's latest decision in the chord lane.
    void show_decision();
    std::uint64_t decisions_shown_ = 0; ///< the rehearsal's accompanist reports seen
    /// A new take on the chart: forgets the bars shown.
    void clear_meter();
    ui::PianoRollView* piano_roll_ = nullptr;
    ui::RobotPanel* robot_panel_ = nullptr;
    QLabel* server_label_ = nullptr;
    QMenu* recent_menu_ = nullptr;
    QMenu* remove_menu_ = nullptr;
    QAction* add_plugin_ = nullptr;
    QAction* new_ = nullptr;
    QAction* demo_ = nullptr;
    QAction* open_ = nullptr;
    QAction* save_ = nullptr;
    QAction* save_as_ = nullptr;
    QAction* quit_ = nullptr;
    QAction* play_ = nullptr;
    QAction* stop_ = nullptr;
    QAction* reset_ = nullptr;
    QAction* record_ = nullptr;
    QAction* export_ = nullptr;
    QAction* player_ = nullptr;
};

} // namespace duet::window
