#include "engine/session_document.hpp"

#include "robot.lv2/robot_uris.hpp"
#include "robot/keyboard_file.hpp"

#include <algorithm>
#include <utility>

namespace duet::engine {

namespace {

/// How long after opening the baseline is taken: the plugins have settled by then.
constexpr std::chrono::seconds kSettleTime{1};

} // namespace

SessionDocument::SessionDocument(RehearsalOptions options, std::size_t refresh_every)
    : options_(std::move(options)), refresh_every_(refresh_every) {}

SessionDocument::~SessionDocument() = default;

RehearsalOptions SessionDocument::options_for(const std::filesystem::path& file) const {
    RehearsalOptions o = options_;
    if (!file.empty())
        o.base_dir = std::filesystem::absolute(file).parent_path();
    return o;
}

void SessionDocument::open(const Session& session, const std::filesystem::path& file) {
    std::optional<Session> previous;
    const std::filesystem::path previous_file = file_;
    const std::optional<Session> previous_baseline = baseline_;
    const auto previous_opened_at = opened_at_;
    if (supervisor_)
        previous = current();
    close();
    reopen_problem_.clear();
    try {
        supervisor_ = std::make_unique<Supervisor>(session, options_for(file), refresh_every_);
    } catch (const std::exception& e) {
        if (previous) {
            try {
                supervisor_ = std::make_unique<Supervisor>(*previous, options_for(previous_file),
                                                           refresh_every_);
                file_ = previous_file;
                baseline_ = previous_baseline; // still what counts as saved
                opened_at_ = previous_opened_at;
                check_dirty();
            } catch (const std::exception& again) {
                reopen_problem_ = again.what();
            }
        }
        throw SessionDocumentError(e.what());
    }
    file_ = file;
    baseline_.reset();
    dirty_ = false;
    opened_at_ = std::chrono::steady_clock::now();
}

Session SessionDocument::current() {
    if (!supervisor_)
        throw SessionDocumentError("no session is open");
    if (Rehearsal* r = supervisor_->rehearsal())
        return r->capture();
    return supervisor_->last_known();
}

void SessionDocument::save(const std::filesystem::path& file) {
    const Session now = current();
    now.save(file);
    file_ = file;
    baseline_ = now;
    dirty_ = false;
}

void SessionDocument::close() {
    supervisor_.reset();
    baseline_.reset();
    dirty_ = false;
    file_.clear();
}

bool SessionDocument::check_dirty() {
    Rehearsal* r = rehearsal();
    if (r == nullptr) {
        // Closed, or the server is away: nothing can have changed meanwhile.
        if (!supervisor_)
            dirty_ = false;
        return dirty_;
    }
    if (!baseline_) {
        if (std::chrono::steady_clock::now() - opened_at_ < kSettleTime)
            return dirty_;
        baseline_ = r->capture(); // what was opened: nothing differs from it yet
        dirty_ = false;
    } else {
        dirty_ = !(r->capture() == *baseline_);
    }
    return dirty_;
}

Rehearsal& SessionDocument::require_rehearsal() {
    if (!supervisor_)
        throw SessionDocumentError("no session is open");
    Rehearsal* r = supervisor_->rehearsal();
    if (r == nullptr)
        throw SessionDocumentError("the JACK server is away: the session cannot change now");
    return *r;
}

void SessionDocument::reopen_with(const Session& changed) {
    // Before the first baseline, the session as it is now (before the change) is what was opened.
    std::optional<Session> saved = baseline_;
    if (!saved)
        saved = current();
    const std::filesystem::path file = file_;
    const auto keep_baseline = [&] {
        // The same session changed (or, when that failed, as it was): what was saved is still
        // what counts as saved.
        baseline_ = saved;
        check_dirty();
    };
    try {
        open(changed, file);
    } catch (...) {
        keep_baseline();
        throw;
    }
    keep_baseline();
}

void SessionDocument::set_player(const PlayerSettings& player) {
    Session session = require_rehearsal().capture();
    session.player = player;
    reopen_with(session);
}

void SessionDocument::add_plugin(const std::string& uri) {
    Rehearsal& r = require_rehearsal();
    const std::vector<host::PluginInfo> installed = r.world().plugins();
    const auto info = std::find_if(installed.begin(), installed.end(),
                                   [&](const host::PluginInfo& p) { return p.uri == uri; });
    if (info == installed.end())
        throw SessionDocumentError("no LV2 plugin <" + uri + "> is installed");
    Session session = r.capture();
    const auto taken = [&](const std::string& candidate) {
        return std::any_of(session.plugins.begin(), session.plugins.end(),
                           [&](const PluginEntry& p) { return p.name == candidate; });
    };
    const std::string& suffix = options_.helper_suffix;
    std::string client = info->name + suffix;
    for (int n = 2; taken(client); ++n)
        client = info->name + " " + std::to_string(n) + suffix;
    session.plugins.push_back({uri, client, {}, {}});
    reopen_with(session);
}

void SessionDocument::remove_plugin(std::size_t index) {
    Session session = require_rehearsal().capture();
    if (index >= session.plugins.size())
        throw SessionDocumentError("the session has no plugin " + std::to_string(index + 1));
    const std::string prefix = session.plugins[index].name + ":";
    session.plugins.erase(session.plugins.begin() + static_cast<std::ptrdiff_t>(index));
    std::erase_if(session.connections, [&](const Connection& c) {
        return c.source.starts_with(prefix) || c.destination.starts_with(prefix);
    });
    reopen_with(session);
}

std::optional<robot::KeyboardCalibration> SessionDocument::keyboard_calibration() {
    Rehearsal* r = rehearsal();
    host::JackInstance* arm = r != nullptr ? r->robot() : nullptr;
    if (arm == nullptr)
        return std::nullopt;
    const std::optional<std::string> text = arm->state_string(plugins::robot::uris::keyboard);
    if (!text)
        return robot::KeyboardCalibration{};
    return robot::parse_keyboard(*text, arm->client_name());
}

void SessionDocument::apply_calibration(const robot::KeyboardCalibration& calibration) {
    Rehearsal* r = rehearsal();
    host::JackInstance* arm = r != nullptr ? r->robot() : nullptr;
    if (arm == nullptr)
        throw SessionDocumentError("this session has no robot");
    if (const auto problem = calibration.problem())
        throw SessionDocumentError(*problem);
    arm->restore_state_string(plugins::robot::uris::keyboard,
                              robot::serialize_keyboard(calibration));
}

} // namespace duet::engine
