#pragma once

#include "engine/rehearsal.hpp"
#include "engine/session.hpp"
#include "engine/supervisor.hpp"
#include "robot/keyboard_geometry.hpp"

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace duet::engine {

/// A change to the open session that could not be made. The session that was open before is
/// open again (or, when even that failed, none is: reopen_problem() says why).
class SessionDocumentError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The open session as a document, whatever shows it (the window, the headless runner, the NSM
/// link): what is open (a Supervisor, which keeps it across the JACK server going away), the file
/// it came from, what counts as saved (the baseline) and whether it has changed since, and the
/// edits that reopen it (the player, adding and removing plugins) or reach a plugin's state (the
/// robot's keyboard calibration).
///
/// Opening never loses the open session: a session that does not open leaves the previous one
/// reopened as it was, and the error says why. The baseline is taken a second after opening,
/// once the plugins have settled (the graph's connections, what the plugins report of their
/// state), so that opening alone never counts as a change; an edit that reopens the session
/// keeps the baseline it had.
///
/// Threads: the owner's thread (a GUI timer, the headless loop) calls everything.
class SessionDocument {
public:
    /// `options` are the rehearsal's; each session file's folder becomes its base_dir.
    explicit SessionDocument(RehearsalOptions options, std::size_t refresh_every = 10);
    ~SessionDocument();
    SessionDocument(const SessionDocument&) = delete;
    SessionDocument& operator=(const SessionDocument&) = delete;

    /// Opens `session`, saved in `file` (empty: a session never saved), in place of the open one.
    /// Throws SessionDocumentError when it does not open, after reopening the previous session.
    void open(const Session& session, const std::filesystem::path& file = {});
    /// Saves the session as it is now to `file`, which becomes the document's file and baseline.
    /// Throws (SessionDocumentError when none is open, or Session::save's errors).
    void save(const std::filesystem::path& file);
    /// Closes the session (nothing is saved).
    void close();

    bool is_open() const { return supervisor_ != nullptr; }
    /// The open rehearsal; null when none is open or its server is away.
    Rehearsal* rehearsal() { return supervisor_ ? supervisor_->rehearsal() : nullptr; }
    /// The supervisor of the open session, or null.
    Supervisor* supervisor() { return supervisor_.get(); }
    /// The session's file; empty for a session never saved (or none open).
    const std::filesystem::path& file() const { return file_; }
    /// The session as it is now (captured from the rehearsal, or the supervisor's last copy while
    /// the server is away); throws SessionDocumentError when none is open.
    Session current();
    /// Why the previous session did not reopen after a failed open (empty when it did).
    const std::string& reopen_problem() const { return reopen_problem_; }

    /// Compares the session with what counts as saved (taking the baseline once the session has
    /// settled) and returns whether it has changed. While the server is away nothing can change.
    bool check_dirty();
    bool dirty() const { return dirty_; }
    /// Whether the baseline has been taken.
    bool settled() const { return baseline_.has_value(); }

    /// The edits. Each reopens the session changed, keeping what counts as saved, and throws
    /// SessionDocumentError when it cannot be made (then nothing changed).
    void set_player(const PlayerSettings& player);
    /// Adds plugin `uri` (one the world knows) under a client name not yet taken: its doap:name
    /// with the rehearsal's helper suffix, numbered from 2 when taken.
    void add_plugin(const std::string& uri);
    /// Removes plugin `index` of the session and its connections.
    void remove_plugin(std::size_t index);

    /// The robot's keyboard calibration as its plugin holds it: nullopt when the session has no
    /// robot; the default calibration when its plugin holds none. Throws
    /// robot::KeyboardFileError when what it holds does not read.
    std::optional<robot::KeyboardCalibration> keyboard_calibration();
    /// Gives the robot `calibration` (kept in its state, so in the session). Throws
    /// SessionDocumentError when there is no robot or the calibration is not usable, and the
    /// plugin's StateError when it refuses it.
    void apply_calibration(const robot::KeyboardCalibration& calibration);

private:
    RehearsalOptions options_for(const std::filesystem::path& file) const;
    /// Opens `changed` in place of the session, from the same file, keeping what counts as saved
    /// whether it opens or not; throws as open() does.
    void reopen_with(const Session& changed);
    Rehearsal& require_rehearsal();

    RehearsalOptions options_;
    std::size_t refresh_every_;
    std::unique_ptr<Supervisor> supervisor_;
    std::filesystem::path file_;
    std::optional<Session> baseline_; ///< as opened or saved, once settled
    std::chrono::steady_clock::time_point opened_at_;
    bool dirty_ = false;
    std::string reopen_problem_;
};

} // namespace duet::engine
