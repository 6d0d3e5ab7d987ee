#include "window/main_window.hpp"

#include "engine/demo.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "robot/keyboard_file.hpp"
#include "widgets/calibration_editor.hpp"
#include "widgets/chord_lane.hpp"
#include "widgets/meter_panel.hpp"
#include "widgets/piano_roll_view.hpp"
#include "widgets/plugin_strip.hpp"
#include "widgets/robot_panel.hpp"
#include "window/player_dialog.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <exception>

namespace duet::window {

namespace {

QString text_of(const std::exception& e) {
    return QString::fromStdString(e.what());
}

QString path_text(const std::filesystem::path& p) {
    return QString::fromStdString(p.string());
}

} // namespace

MainWindow::MainWindow(WindowOptions options, QWidget* parent)
    : QMainWindow(parent), options_(std::move(options)),
      arm_model_(robot::RobotModel::from_file(options_.urdf)), document_(options_.rehearsal, 10),
      recent_(options_.settings_organisation, options_.settings_application) {
    prompt_ = [this](const QString& question) {
        const auto answer = QMessageBox::question(
            this, tr("Unsaved changes"), question,
            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
        if (answer == QMessageBox::Save)
            return UnsavedChoice::save;
        if (answer == QMessageBox::Discard)
            return UnsavedChoice::discard;
        return UnsavedChoice::cancel;
    };
    build_menus();
    build_transport();
    build_layout();
    timer_ = new QTimer(this);
    timer_->setInterval(kRefreshMs);
    connect(timer_, &QTimer::timeout, this, &MainWindow::tick);
    timer_->start();
    update_actions();
    update_title();
    show_status(tr("No session open"));
}

MainWindow::~MainWindow() {
    timer_->stop();
    unbind();
}

// ---- building ---------------------------------------------------------------------------------

void MainWindow::build_menus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    new_ = file->addAction(tr("&New Session"), this, &MainWindow::on_new);
    new_->setShortcut(QKeySequence::New);
    demo_ = file->addAction(tr("Open &Demo Session"), this, &MainWindow::on_demo);
    open_ = file->addAction(tr("&Open…"), this, &MainWindow::on_open);
    open_->setShortcut(QKeySequence::Open);
    recent_menu_ = file->addMenu(tr("Open &Recent"));
    file->addSeparator();
    save_ = file->addAction(tr("&Save"), this, [this] { on_save(); });
    save_->setShortcut(QKeySequence::Save);
    save_as_ = file->addAction(tr("Save &As…"), this, [this] { on_save_as(); });
    save_as_->setShortcut(QKeySequence::SaveAs);
    file->addSeparator();
    quit_ = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit_->setShortcut(QKeySequence::Quit);
    if (options_.session_managed) {
        // The session manager opens and names sessions (NSM API: no Open or Save As).
        for (QAction* a : {new_, demo_, open_, save_as_})
            a->setVisible(false);
        recent_menu_->menuAction()->setVisible(false);
    }
    refill_recent_menu();

    QMenu* plugins = menuBar()->addMenu(tr("&Plugins"));
    add_plugin_ =
        plugins->addAction(tr("&Add Plugin…"), this, [this] { open_add_plugin_dialog(); });
    remove_menu_ = plugins->addMenu(tr("&Remove Plugin"));
    remove_menu_->setEnabled(false);

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About Duet"), this, [this] {
        QMessageBox::about(this, tr("About Duet"),
                           tr("<b>Duet</b><p>Rehearse with a robot co-player: an LSTM accompanist "
                              "that follows you bar by bar, a UR5 arm or a soft synth to play "
                              "its chords, and meters of how well you keep together.</p>"));
    });
}

void MainWindow::build_transport() {
    QToolBar* bar = addToolBar(tr("Transport"));
    bar->setObjectName(QStringLiteral("transport"));
    bar->setMovable(false);
    play_ = bar->addAction(tr("▶ Play"), this, [this] {
        try {
            transport_->play();
            show_status(tr("Playing the melody"));
        } catch (const std::exception& e) {
            show_status(tr("Cannot play: %1").arg(text_of(e)));
        }
    });
    play_->setToolTip(tr("Start the built-in player from the beginning of its melody (Space)"));
    play_->setShortcut(Qt::Key_Space);
    stop_ = bar->addAction(tr("■ Stop"), this, [this] {
        try {
            transport_->stop();
            show_status(tr("Stopped"));
        } catch (const std::exception& e) {
            show_status(tr("Cannot stop: %1").arg(text_of(e)));
        }
    });
    stop_->setToolTip(tr("Stop the built-in player"));
    reset_ = bar->addAction(tr("↺ Reset phrase"), this, [this] {
        transport_->reset_phrase();
        clear_meter();
        show_status(tr("Phrase reset: the next note is bar 1"));
    });
    reset_->setToolTip(tr("End the accompanist's phrase now: its chords stop and the next note "
                          "starts bar 1"));
    bar->addSeparator();
    record_ = bar->addAction(tr("● Record"));
    record_->setCheckable(true);
    record_->setToolTip(tr("Record the take: both voices from now (or from the player's start)"));
    connect(record_, &QAction::toggled, this, &MainWindow::on_record);
    export_ = bar->addAction(tr("Export Take…"), this, &MainWindow::on_export);
    bar->addSeparator();
    player_ = bar->addAction(tr("Player…"), this, [this] { open_player_dialog(); });
    player_->setToolTip(tr("The built-in player: its melody, tempo drift and timing jitter"));
    export_->setToolTip(tr("Write the take as MIDI, WAV and a JSON report"));
}

void MainWindow::build_layout() {
    auto* rack = new QWidget;
    rack_layout_ = new QVBoxLayout(rack);
    rack_layout_->addStretch(1);
    auto* rack_scroll = new QScrollArea;
    rack_scroll->setObjectName(QStringLiteral("rack"));
    rack_scroll->setWidget(rack);
    rack_scroll->setWidgetResizable(true);
    rack_scroll->setMinimumWidth(340);

    chord_lane_ = new ui::ChordLane;
    piano_roll_ = new ui::PianoRollView;
    piano_roll_->set_span(kPianoRollSeconds);
    meter_panel_ = new ui::MeterPanel;
    auto* centre = new QSplitter(Qt::Vertical);
    centre->addWidget(chord_lane_);
    centre->addWidget(piano_roll_);
    centre->addWidget(meter_panel_);
    centre->setStretchFactor(1, 2);
    centre->setStretchFactor(2, 2);

    robot_panel_ = new ui::RobotPanel(arm_model_);
    connect(robot_panel_, &ui::RobotPanel::calibrate_requested, this,
            [this] { open_calibration_editor(); });
    connect(robot_panel_, &ui::RobotPanel::piano_port_chosen, this, [this](const QString& port) {
        if (engine::Rehearsal* r = rehearsal()) {
            r->set_piano_port(port.toStdString());
            r->poll();
            show_status(tr("The piano's MIDI output: %1").arg(port.isEmpty() ? tr("none") : port));
        }
    });

    auto* main = new QSplitter(Qt::Horizontal);
    main->addWidget(rack_scroll);
    main->addWidget(centre);
    main->addWidget(robot_panel_);
    main->setStretchFactor(1, 3);
    main->setStretchFactor(2, 2);
    setCentralWidget(main);

    server_label_ = new QLabel;
    statusBar()->addPermanentWidget(server_label_);
    resize(1500, 900);
}

// ---- sessions ---------------------------------------------------------------------------------

engine::Rehearsal* MainWindow::rehearsal() {
    return document_.rehearsal();
}

QString MainWindow::open_session(const engine::Session& session,
                                 const std::filesystem::path& file) {
    close_widgets();
    try {
        document_.open(session, file);
    } catch (const std::exception& e) {
        // The previous session is open again, when there was one and it reopened.
        if (document_.is_open())
            bind();
        else if (!document_.reopen_problem().empty())
            show_status(tr("The previous session could not be reopened either: %1")
                            .arg(QString::fromStdString(document_.reopen_problem())));
        update_actions();
        update_title();
        emit session_changed();
        return text_of(e);
    }
    bind();
    if (!file.empty())
        recent_.add(path_text(file));
    refill_recent_menu();
    update_actions();
    update_title();
    show_status(file.empty() ? tr("New session") : tr("Opened %1").arg(path_text(file)));
    emit session_changed();
    return {};
}

QString MainWindow::open_file(const std::filesystem::path& file) {
    engine::Session session;
    try {
        session = engine::Session::load(file); // validated whole before anything closes
    } catch (const std::exception& e) {
        return text_of(e);
    }
    return open_session(session, file);
}

QString MainWindow::save_to(const std::filesystem::path& file) {
    try {
        document_.save(file);
    } catch (const std::exception& e) {
        return text_of(e);
    }
    recent_.add(path_text(file));
    refill_recent_menu();
    update_title();
    show_status(tr("Saved %1").arg(path_text(file)));
    return {};
}

void MainWindow::close_widgets() {
    record_->blockSignals(true);
    record_->setChecked(false);
    record_->blockSignals(false);
    unbind();
}

void MainWindow::close_session() {
    if (!document_.is_open())
        return;
    close_widgets();
    document_.close();
    update_actions();
    update_title();
    emit session_changed();
}

void MainWindow::check_dirty() {
    document_.check_dirty();
    update_title();
}

bool MainWindow::settle_unsaved_changes() {
    check_dirty();
    if (!document_.dirty())
        return true;
    const QString name = document_.file().empty()
                             ? tr("The new session")
                             : QFileInfo(path_text(document_.file())).fileName();
    switch (prompt_(tr("%1 has unsaved changes. Save them?").arg(name))) {
    case UnsavedChoice::save:
        return on_save();
    case UnsavedChoice::discard:
        return true;
    case UnsavedChoice::cancel:
        return false;
    }
    return false;
}

// ---- binding the widgets to the open rehearsal
// ---------------------------------------------------

void MainWindow::bind() {
    unbind();
    engine::Rehearsal* r = rehearsal();
    if (r == nullptr)
        return;
    transport_ = std::make_unique<engine::Transport>(*r);
    for (const auto& instance : r->plugins()) {
        surfaces_.push_back(std::make_unique<InstanceSurface>(r->world(), *instance));
        auto* strip = new ui::PluginStrip(*surfaces_.back());
        strip->setTitle(QString::fromStdString(instance->client_name()));
        connect(strip, &ui::PluginStrip::control_refused, this, [this](const QString& symbol) {
            show_status(tr("The plugin did not take the change of %1").arg(symbol));
        });
        connect(strip, &ui::PluginStrip::parameter_refused, this, [this](const QString& label) {
            show_status(tr("The plugin did not take the new %1").arg(label));
        });
        connect(strip, &ui::PluginStrip::preset_failed, this, [this](const QString& label) {
            show_status(tr("The preset %1 could not be loaded").arg(label));
        });
        rack_layout_->insertWidget(rack_layout_->count() - 1, strip);
        strips_.push_back(strip);
    }
    const auto surface_of = [&](host::JackInstance* instance) -> ui::ControlSurface* {
        for (const auto& s : surfaces_)
            if (&s->instance() == instance)
                return s.get();
        return nullptr;
    };
    chord_lane_->set_surface(surface_of(r->accompanist()));
    decisions_shown_ = r->accompanist_reports_taken();
    meter_panel_->set_surface(surface_of(r->meter()));
    meter_messages_read_ = r->meter_messages_taken();
    clear_meter();
    robot_panel_->set_surface(surface_of(r->robot()));
    offer_piano_ports();
    piano_roll_->clear();
    refill_remove_menu();
    const auto rate = r->sample_rate();
    server_label_->setText(tr("JACK %1 · %2 Hz")
                               .arg(r->server_name().empty()
                                        ? tr("default server")
                                        : QString::fromStdString(r->server_name()))
                               .arg(rate));
}

void MainWindow::unbind() {
    // The widgets let go of the surfaces before the surfaces (and then the instances) go.
    chord_lane_->set_surface(nullptr);
    meter_panel_->set_surface(nullptr);
    robot_panel_->set_surface(nullptr);
    for (ui::PluginStrip* strip : strips_)
        delete strip;
    strips_.clear();
    surfaces_.clear();
    transport_.reset();
}

// ---- the player ---------------------------------------------------------------------------------

QString MainWindow::edit(const std::function<void(engine::SessionDocument&)>& change) {
    if (!document_.is_open())
        return tr("no session is open");
    close_widgets();
    QString error;
    try {
        change(document_);
    } catch (const std::exception& e) {
        error = text_of(e);
    }
    // The session changed, or as it was when the change failed.
    if (document_.is_open())
        bind();
    update_actions();
    update_title();
    emit session_changed();
    return error;
}

QString MainWindow::set_player(const engine::PlayerSettings& player) {
    return edit([&](engine::SessionDocument& d) { d.set_player(player); });
}

// ---- plugins ----------------------------------------------------------------------------------

QString MainWindow::add_plugin(const std::string& uri) {
    return edit([&](engine::SessionDocument& d) { d.add_plugin(uri); });
}

QString MainWindow::remove_plugin(std::size_t index) {
    return edit([&](engine::SessionDocument& d) { d.remove_plugin(index); });
}

QDialog* MainWindow::open_add_plugin_dialog() {
    engine::Rehearsal* r = rehearsal();
    if (r == nullptr)
        return nullptr;
    auto* dialog = new QDialog(this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowTitle(tr("Add a Plugin"));
    auto* filter = new QLineEdit;
    filter->setPlaceholderText(tr("Filter by name or URI"));
    auto* list = new QListWidget;
    for (const host::PluginInfo& info : r->world().plugins()) {
        auto* item = new QListWidgetItem(QString::fromStdString(info.name), list);
        item->setToolTip(QString::fromStdString(info.uri));
        item->setData(Qt::UserRole, QString::fromStdString(info.uri));
    }
    list->sortItems();
    connect(filter, &QLineEdit::textChanged, list, [list](const QString& text) {
        for (int i = 0; i < list->count(); ++i) {
            QListWidgetItem* item = list->item(i);
            item->setHidden(!item->text().contains(text, Qt::CaseInsensitive) &&
                            !item->toolTip().contains(text, Qt::CaseInsensitive));
        }
    });
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    connect(buttons, &QDialogButtonBox::accepted, dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
    connect(list, &QListWidget::itemDoubleClicked, dialog, &QDialog::accept);
    connect(dialog, &QDialog::accepted, this, [this, list] {
        if (QListWidgetItem* item = list->currentItem())
            if (const QString error = add_plugin(item->data(Qt::UserRole).toString().toStdString());
                !error.isEmpty())
                QMessageBox::warning(this, tr("Cannot add the plugin"), error);
    });
    auto* layout = new QVBoxLayout(dialog);
    layout->addWidget(filter);
    layout->addWidget(list);
    layout->addWidget(buttons);
    dialog->resize(520, 480);
    dialog->setWindowModality(Qt::WindowModal);
    dialog->show();
    return dialog;
}

void MainWindow::refill_remove_menu() {
    remove_menu_->clear();
    engine::Rehearsal* r = rehearsal();
    if (r != nullptr)
        for (std::size_t i = 0; i < r->plugins().size(); ++i)
            // Deferred: reopening refills this menu, which deletes the action being triggered.
            remove_menu_->addAction(
                QString::fromStdString(r->plugins()[i]->client_name()), this, [this, i] {
                    QTimer::singleShot(0, this, [this, i] {
                        if (const QString error = remove_plugin(i); !error.isEmpty())
                            QMessageBox::warning(this, tr("Cannot remove the plugin"), error);
                    });
                });
    remove_menu_->setEnabled(!remove_menu_->isEmpty());
}

QDialog* MainWindow::open_player_dialog() {
    engine::Rehearsal* r = rehearsal();
    if (r == nullptr)
        return nullptr;
    auto* dialog = new PlayerDialog(r->capture().player, this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(dialog, &QDialog::accepted, this, [this, dialog] {
        if (const QString error = set_player(dialog->settings()); !error.isEmpty())
            QMessageBox::warning(this, tr("Cannot change the player"), error);
    });
    dialog->setWindowModality(Qt::WindowModal);
    dialog->show();
    return dialog;
}

// ---- the keyboard calibration ------------------------------------------------------------------

std::optional<robot::KeyboardCalibration> MainWindow::keyboard_calibration() {
    try {
        return document_.keyboard_calibration();
    } catch (const std::exception& e) {
        show_status(tr("The robot's calibration does not read: %1").arg(text_of(e)));
        return robot::KeyboardCalibration{};
    }
}

QString MainWindow::apply_calibration(const robot::KeyboardCalibration& calibration) {
    try {
        document_.apply_calibration(calibration);
    } catch (const std::exception& e) {
        return text_of(e);
    }
    show_status(tr("The robot has a new keyboard calibration"));
    return {};
}

ui::CalibrationEditor* MainWindow::open_calibration_editor() {
    const std::optional<robot::KeyboardCalibration> current = keyboard_calibration();
    if (!current)
        return nullptr;
    auto* editor = new ui::CalibrationEditor(*current, this);
    editor->setAttribute(Qt::WA_DeleteOnClose);
    editor->set_pose_source([this]() -> std::optional<robot::Joints> {
        engine::Rehearsal* r = rehearsal();
        host::JackInstance* arm = r != nullptr ? r->robot() : nullptr;
        if (arm == nullptr)
            return std::nullopt;
        robot::Joints q;
        for (int j = 0; j < robot::kJointCount; ++j)
            q[j] = arm->control("joint_" + std::to_string(j + 1));
        return q;
    });
    connect(editor, &QDialog::accepted, this, [this, editor] {
        if (const QString error = apply_calibration(editor->calibration()); !error.isEmpty())
            QMessageBox::warning(this, tr("Cannot calibrate the robot"), error);
    });
    editor->setWindowModality(Qt::WindowModal);
    editor->show();
    return editor;
}

// ---- the timer ----------------------------------------------------------------------------------

QString MainWindow::partner_text(const engine::ArmLinkState& state) {
    QString what = QString::fromStdString(std::string(engine::name(state.partner)));
    if (state.partner == engine::PartnerSource::none)
        return tr("nothing: choose the piano's MIDI output (robot mode)");
    if (state.partner == engine::PartnerSource::arm_keys)
        what += tr(" (%1 mode)").arg(QString::fromStdString(state.mode));
    return tr("%1 — %2").arg(what, QString::fromStdString(state.partner_port));
}

void MainWindow::offer_piano_ports() {
    engine::Rehearsal* r = rehearsal();
    if (r == nullptr)
        return;
    QStringList ports;
    for (const std::string& p : r->foreign_midi_outputs())
        ports << QString::fromStdString(p);
    if (ports == offered_piano_ports_ && r->piano_port() == offered_piano_port_)
        return;
    offered_piano_ports_ = ports;
    offered_piano_port_ = r->piano_port();
    robot_panel_->set_piano_ports(ports, QString::fromStdString(r->piano_port()));
}

void MainWindow::tick() {
    // Nothing may escape a slot; a failure shows in the status bar and the next tick tries again.
    try {
        refresh_all();
    } catch (const std::exception& e) {
        show_status(tr("Error: %1").arg(text_of(e)));
    }
}

void MainWindow::refresh_all() {
    ++ticks_;
    // A session whose server has gone: the widgets let go of it at once, before anything reads
    // a dead client; the supervisor then reports the loss.
    if (engine::Rehearsal* r = rehearsal();
        r && !r->server_alive() && (transport_ || !surfaces_.empty()))
        unbind();
    if (engine::Supervisor* supervisor = document_.supervisor();
        supervisor && ticks_ % kSuperviseEvery == 0) {
        switch (supervisor->tick()) {
        case engine::Supervisor::Event::lost: {
            record_->setChecked(false);
            const QString reason = QString::fromStdString(supervisor->lost_reason());
            server_label_->setText(tr("JACK server gone — waiting for it to return"));
            show_status(tr("The JACK server went away (%1); the session reopens when it returns")
                            .arg(reason));
            update_actions();
            emit server_lost(reason);
            break;
        }
        case engine::Supervisor::Event::restored:
            bind();
            show_status(tr("The JACK server is back: the session was reopened"));
            update_actions();
            emit server_restored();
            break;
        case engine::Supervisor::Event::running:
        case engine::Supervisor::Event::waiting:
            break;
        }
    }
    if (rehearsal() != nullptr && rehearsal()->server_alive()) {
        for (ui::PluginStrip* strip : strips_)
            strip->refresh();
        chord_lane_->refresh();
        rehearsal()->poll();
        show_decision();
        meter_panel_->set_partner(partner_text(rehearsal()->arm_link().state()));
        meter_panel_->refresh();
        show_meter_bars();
        robot_panel_->refresh();
        if (transport_) {
            transport_->poll();
            engine::Transport::Monitor m = transport_->monitor(kPianoRollSeconds);
            piano_roll_->show_notes(std::move(m.human), std::move(m.partner), m.now);
        }
        if (!document_.settled() || ticks_ % (1000 / kRefreshMs) == 0) {
            check_dirty();
            offer_piano_ports();
        }
        update_actions();
    }
}

// ---- actions
// --------------------------------------------------------------------------------------

void MainWindow::update_actions() {
    const bool open = rehearsal() != nullptr;
    player_->setEnabled(open);
    add_plugin_->setEnabled(open);
    const bool player = open && transport_ && transport_->has_player();
    play_->setEnabled(player);
    stop_->setEnabled(player && transport_->playing());
    reset_->setEnabled(open && rehearsal()->accompanist() != nullptr);
    record_->setEnabled(open && transport_ && transport_->can_record());
    export_->setEnabled(open && transport_ && transport_->has_take());
    save_->setEnabled(document_.is_open());
    save_as_->setEnabled(document_.is_open() && !options_.session_managed);
}

void MainWindow::update_title() {
    const std::filesystem::path& file = document_.file();
    QString name = file.empty() ? tr("New session") : QFileInfo(path_text(file)).fileName();
    if (!document_.is_open())
        name = tr("No session");
    setWindowTitle(QStringLiteral("%1%2 — Duet")
                       .arg(name, document_.dirty() ? QStringLiteral(" *") : QString()));
}

void MainWindow::show_status(const QString& text) {
    status_ = text;
    statusBar()->showMessage(text);
}

QString MainWindow::status_text() const {
    return status_;
}

void MainWindow::refill_recent_menu() {
    recent_menu_->clear();
    const QStringList files = recent_.files();
    for (const QString& f : files) {
        // Deferred: opening refills this menu, which deletes the action being triggered.
        QAction* open = recent_menu_->addAction(QFileInfo(f).fileName(), this, [this, f] {
            QTimer::singleShot(0, this, [this, f] {
                if (!settle_unsaved_changes())
                    return;
                if (const QString error = open_file(f.toStdString()); !error.isEmpty())
                    QMessageBox::warning(this, tr("Cannot open the session"), error);
            });
        });
        open->setToolTip(f);
    }
    recent_menu_->setEnabled(!files.isEmpty());
}

void MainWindow::on_new() {
    if (!settle_unsaved_changes())
        return;
    if (const QString error = open_session(engine::new_session(options_.rehearsal.helper_suffix));
        !error.isEmpty())
        QMessageBox::warning(this, tr("Cannot open a new session"), error);
}

void MainWindow::on_demo() {
    if (!settle_unsaved_changes())
        return;
    try {
        const engine::Session demo =
            engine::demo_session(engine::default_demo_melody(), options_.rehearsal.helper_suffix);
        if (const QString error = open_session(demo); !error.isEmpty())
            QMessageBox::warning(this, tr("Cannot open the demo session"), error);
    } catch (const std::exception& e) {
        QMessageBox::warning(this, tr("Cannot open the demo session"), text_of(e));
    }
}

void MainWindow::on_open() {
    if (!settle_unsaved_changes())
        return;
    const QString file = QFileDialog::getOpenFileName(this, tr("Open Session"), QString(),
                                                      tr("Duet sessions (*.json);;All files (*)"));
    if (file.isEmpty())
        return;
    if (const QString error = open_file(file.toStdString()); !error.isEmpty())
        QMessageBox::warning(this, tr("Cannot open the session"), error);
}

bool MainWindow::on_save() {
    if (document_.file().empty())
        return on_save_as();
    if (const QString error = save_to(document_.file()); !error.isEmpty()) {
        QMessageBox::warning(this, tr("Cannot save the session"), error);
        return false;
    }
    return true;
}

bool MainWindow::on_save_as() {
    if (options_.session_managed)
        return on_save();
    QString file = QFileDialog::getSaveFileName(this, tr("Save Session"), QString(),
                                                tr("Duet sessions (*.json)"));
    if (file.isEmpty())
        return false;
    if (QFileInfo(file).suffix().isEmpty())
        file += QStringLiteral(".json");
    if (const QString error = save_to(file.toStdString()); !error.isEmpty()) {
        QMessageBox::warning(this, tr("Cannot save the session"), error);
        return false;
    }
    return true;
}

void MainWindow::show_decision() {
    const auto& reports = rehearsal()->accompanist_reports();
    if (rehearsal()->accompanist_reports_taken() == decisions_shown_ || reports.empty())
        return;
    decisions_shown_ = rehearsal()->accompanist_reports_taken();
    const plugins::accompanist::BarDecision& d = reports.back();
    std::vector<ui::ChordCandidate> candidates;
    if (d.played)
        for (std::size_t c = 0; c < d.probabilities.size(); ++c)
            candidates.push_back({static_cast<float>(c), d.probabilities[c]});
    chord_lane_->show_decision(static_cast<int>(d.number), d.played ? float(d.chord) : -1.0f,
                               std::move(candidates));
}

void MainWindow::clear_meter() {
    bar_gaps_.clear();
    meter_panel_->clear();
}

void MainWindow::show_meter_bars() {
    const engine::Rehearsal* r = rehearsal();
    if (r == nullptr)
        return;
    const auto& messages = r->meter_messages();
    const std::uint64_t taken = r->meter_messages_taken();
    // The messages not read yet are the last (taken − read) kept.
    const std::uint64_t unread =
        std::min<std::uint64_t>(taken - meter_messages_read_, messages.size());
    for (auto m = messages.end() - static_cast<std::ptrdiff_t>(unread); m != messages.end(); ++m) {
        if (m->kind == plugins::meter::BarMessage::Kind::reset)
            bar_gaps_.clear(); // the meter began a new take
        else if (m->time_gap)
            bar_gaps_[m->number] = *m->time_gap * 1000.0;
        else
            bar_gaps_.erase(m->number);
    }
    meter_messages_read_ = taken;
    QList<QPointF> points;
    for (const auto& [bar, gap] : bar_gaps_)
        points.append(QPointF(static_cast<double>(bar), gap));
    meter_panel_->show_bars(points);
}

void MainWindow::on_record(bool on) {
    if (!transport_)
        return;
    try {
        if (on) {
            transport_->record();
            clear_meter();
            show_status(transport_->has_player() && !transport_->playing()
                            ? tr("Recording: the take starts with the player (Play)")
                            : tr("Recording"));
        } else {
            transport_->stop_recording();
            const auto take = transport_->take();
            show_status(tr("Take recorded: %1 melody notes, %2 chord notes")
                            .arg(take ? take->melody.size() : 0)
                            .arg(take ? take->chords.size() : 0));
        }
    } catch (const std::exception& e) {
        show_status(tr("Cannot record: %1").arg(text_of(e)));
        record_->blockSignals(true);
        record_->setChecked(false);
        record_->blockSignals(false);
    }
    update_actions();
}

QString MainWindow::export_take_to(const QString& dir) {
    if (!transport_)
        return tr("no session is open");
    try {
        const engine::TakeFiles files = transport_->export_take(dir.toStdString());
        show_status(
            tr("Exported the take: %1, %2%3")
                .arg(path_text(files.midi), path_text(files.json),
                     files.wav.empty() ? QString() : QStringLiteral(", ") + path_text(files.wav)));
        return {};
    } catch (const std::exception& e) {
        return text_of(e);
    }
}

void MainWindow::on_export() {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export the Take to"));
    if (dir.isEmpty())
        return;
    if (const QString error = export_take_to(dir); !error.isEmpty())
        QMessageBox::warning(this, tr("Cannot export the take"), error);
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!settle_unsaved_changes()) {
        event->ignore();
        return;
    }
    timer_->stop();
    unbind();
    document_.close();
    event->accept();
}

} // namespace duet::window
