#include "engine/rehearsal.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "accompany/offline.hpp"
#include "engine/session_plugins.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "paths/paths.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "synth/soundfont.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <thread>

#include <jack/jack.h>

namespace duet::engine {

namespace acc = duet::plugins::accompanist;
namespace met = duet::plugins::meter;
namespace rob = duet::plugins::robot;

namespace {

/// The full names of the ports JACK lists for `flags` and `type`.
std::vector<std::string> list_ports(jack_client_t* client, const char* type, unsigned long flags) {
    std::vector<std::string> names;
    const char** ports = jack_get_ports(client, nullptr, type, flags);
    for (const char** p = ports; p != nullptr && *p != nullptr; ++p)
        names.emplace_back(*p);
    if (ports != nullptr)
        jack_free(ports);
    return names;
}

std::string client_of(const std::string& port) {
    return port.substr(0, port.find(':'));
}

} // namespace

Rehearsal::Rehearsal(const Session& session, RehearsalOptions options)
    : session_(session), options_(std::move(options)) {
    // What can fail without JACK is checked first: the melody and the soundfont.
    if (session_.player.enabled)
        played_ = perform(session_.player, resolve(session_.player.melody));
    std::filesystem::path soundfont;
    if (session_.synth.enabled) {
        if (!session_.synth.soundfont.empty()) {
            soundfont = resolve(session_.synth.soundfont);
        } else {
            const auto found = synth::find_soundfont();
            if (!found)
                throw std::runtime_error("no General MIDI soundfont found for the synth (install "
                                         "fluid-soundfont-gm or set DUET_SOUNDFONT)");
            soundfont = *found;
        }
    }

    server_ = std::make_unique<Server>(options_.server, options_.say);
    world_ =
        std::make_unique<host::World>(options_.lv2_path ? options_.lv2_path : paths::lv2_path());
    say("lv2: plugins from " + world_->search_path());
    observer_ = std::make_unique<jack::Client>("Duet" + options_.helper_suffix, server_name());
    ignored_.insert(observer_->name());
    open_plugins();
    if (session_.synth.enabled) {
        synth_ =
            std::make_unique<SynthClient>(soundfont, session_.synth.client_name, server_name());
        say("synth: " + synth_->client_name() + " (soundfont " + soundfont.filename().string() +
            ", " + std::to_string(synth_->client().sample_rate()) + " Hz)");
    }
    if (session_.player.enabled)
        open_player();
    connect_all();
    // The arm reports the lead it needs from its first period on: the accompanist is told it
    // before the first note. Bounded: an arm that does not run says why in its status.
    if (host::JackInstance* arm = robot(); arm && !arm->bypassed()) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
        while (!(arm->control(rob::symbols::lead) > 0.0f) &&
               std::chrono::steady_clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    poll_and_say();
}

Rehearsal::~Rehearsal() = default;

std::filesystem::path Rehearsal::resolve(const std::string& path) const {
    const std::filesystem::path p(path);
    if (p.is_absolute() || options_.base_dir.empty())
        return p;
    return options_.base_dir / p;
}

void Rehearsal::say(const std::string& line) const {
    if (options_.say)
        options_.say(line);
}

void Rehearsal::open_plugins() {
    for (const PluginEntry& entry : session_.plugins) {
        host::InstanceOptions instance_options;
        instance_options.server = server_name();
        instance_options.client_name = entry.name;
        auto instance = std::make_unique<host::JackInstance>(*world_, entry.uri, instance_options);
        apply_entry(*instance, entry, session_.robot.mode);
        say("plugin: " + instance->client_name() + " (" + entry.uri + ")" +
            (entry.bypassed ? ", bypassed" : ""));
        plugins_.push_back(std::move(instance));
    }
    if (robot())
        say("robot: " + session_.robot.mode + " mode");
}

void Rehearsal::take_messages() {
    const auto map = [this](const char* uri) { return world_->urids().map(uri); };
    for (const auto& instance : plugins_) {
        std::vector<host::PortAtomEvent> events = instance->drain_atom_outputs();
        if (events.empty())
            continue;
        const bool meter = instance->uri() == met::uris::plugin;
        const bool accompanist = instance->uri() == acc::uris::plugin;
        if (meter && !message_reader_)
            message_reader_ = std::make_unique<met::BarMessageReader>(map);
        if (accompanist && !report_reader_)
            report_reader_ = std::make_unique<acc::BarReportReader>(map);
        for (const host::PortAtomEvent& e : events) {
            std::string problem;
            const auto size = static_cast<std::uint32_t>(e.event.body.size());
            if (meter) {
                if (auto message = message_reader_->read(e.event.frame, e.event.type,
                                                         e.event.body.data(), size, problem)) {
                    meter_messages_.push_back(*message);
                    ++meter_messages_taken_;
                } else {
                    say("meter: a message left out: " + problem);
                }
            } else if (accompanist) {
                if (auto report = report_reader_->read(e.event.frame, e.event.type,
                                                       e.event.body.data(), size, problem)) {
                    accompanist_reports_.push_back(*report);
                    ++accompanist_reports_taken_;
                } else
                    say("accompanist: a report left out: " + problem);
            }
        }
    }
    const auto keep_latest = [](auto& messages) {
        if (messages.size() > kKeptMessages)
            messages.erase(messages.begin(),
                           messages.end() - static_cast<std::ptrdiff_t>(kKeptMessages));
    };
    keep_latest(meter_messages_);
    keep_latest(accompanist_reports_);
}

void Rehearsal::open_player() {
    const double rate = observer_->sample_rate();
    std::vector<jack::MidiEvent> events;
    for (const accompany::TimedMessage& m : accompany::to_messages(played_.notes, rate)) {
        jack::MidiEvent e = m.message;
        e.frame = static_cast<std::uint32_t>(m.frame);
        events.push_back(e);
    }
    player_ = std::make_unique<jack::MidiPlayer>(std::move(events), session_.player.client_name,
                                                 server_name());
    say("player: " + player_->client().name() + " plays " + played_.melody_path.string() + " (" +
        std::to_string(played_.notes.size()) + " notes)");
}

void Rehearsal::try_connect(const std::string& source, const std::string& destination) {
    try {
        observer_->connect(source, destination);
    } catch (const jack::JackError& e) {
        warnings_.push_back(source + " -> " + destination + ": " + e.what());
        say("warning: cannot connect " + source + " -> " + destination + " (" + e.what() + ")");
    }
}

void Rehearsal::connect_all() {
    host::JackInstance* acc_instance = accompanist();
    host::JackInstance* arm = robot();
    host::JackInstance* met_instance = meter();
    if (options_.default_connections) {
        PatchClients parts;
        parts.accompanist = acc_instance ? acc_instance->client_name() : "";
        parts.robot = arm ? arm->client_name() : "";
        parts.meter = met_instance ? met_instance->client_name() : "";
        parts.player_port = player_ ? player_->port_name() : "";
        for (const Connection& c : default_connections(parts))
            try_connect(c.source, c.destination);
    }
    if (synth_ && session_.synth.connect_to_playback) {
        if (synth_->connect_to_playback() == 0)
            say("synth: the server has no playback ports; out_L/out_R stay unconnected");
    }
    if (session_.keyboard.auto_connect && acc_instance) {
        std::string port = session_.keyboard.port;
        if (port.empty()) {
            const auto hardware = list_ports(observer_->handle(), JACK_DEFAULT_MIDI_TYPE,
                                             JackPortIsPhysical | JackPortIsOutput);
            if (!hardware.empty())
                port = hardware.front();
        }
        if (port.empty()) {
            say("keyboard: no hardware MIDI input found to connect");
        } else {
            try_connect(port, acc_instance->jack_port_name(acc::symbols::melody_in));
            say("keyboard: " + port + " -> " +
                acc_instance->jack_port_name(acc::symbols::melody_in));
            if (met_instance) // the meter hears the human as the accompanist does
                try_connect(port, met_instance->jack_port_name(met::symbols::human_in));
        }
    }
    for (const Connection& c : session_.connections)
        try_connect(c.source, c.destination);
}

host::JackInstance* Rehearsal::find_plugin(const std::string& uri) const {
    for (const auto& p : plugins_)
        if (p->uri() == uri)
            return p.get();
    return nullptr;
}

host::JackInstance* Rehearsal::accompanist() const {
    return find_plugin(acc::uris::plugin);
}
host::JackInstance* Rehearsal::robot() const {
    return find_plugin(rob::uris::plugin);
}
host::JackInstance* Rehearsal::meter() const {
    return find_plugin(met::uris::plugin);
}

Rehearsal::NextPlayback Rehearsal::next_playback() const {
    if (!player_)
        throw std::logic_error("this session has no player");
    const double rate = observer_->sample_rate();
    const jack_nframes_t now = player_->client().frame_time();
    const std::optional<jack_nframes_t> previous = player_->start_frame();
    if (!previous) {
        const auto ahead = static_cast<jack_nframes_t>(std::lround(0.5 * rate));
        return {now + ahead, 0.5};
    }
    const auto bar = static_cast<std::int64_t>(std::llround(bar_seconds() * rate));
    // Frame times wrap at 2^32: distances are taken from the previous start.
    std::int64_t ahead = std::llround(played_.loop_period * rate);
    const auto elapsed = static_cast<std::int64_t>(static_cast<jack_nframes_t>(now - *previous));
    // A period of margin: the request must reach the process thread before its frame.
    const std::int64_t earliest =
        elapsed + static_cast<std::int64_t>(player_->client().buffer_size());
    if (ahead < earliest && bar > 0)
        ahead += (earliest - ahead + bar - 1) / bar * bar;
    return {*previous + static_cast<jack_nframes_t>(ahead),
            static_cast<double>(ahead - elapsed) / rate};
}

void Rehearsal::start_player_at(jack_nframes_t frame) {
    if (!player_)
        throw std::logic_error("this session has no player");
    player_->start_at(frame);
}

jack_nframes_t Rehearsal::start_player(double delay) {
    if (!player_)
        throw std::logic_error("this session has no player");
    const auto ahead =
        static_cast<jack_nframes_t>(std::lround(std::max(0.0, delay) * observer_->sample_rate()));
    const jack_nframes_t start = player_->client().frame_time() + ahead;
    player_->start_at(start);
    return start;
}

std::vector<jack::Client*> Rehearsal::clients() const {
    std::vector<jack::Client*> all;
    for (const auto& p : plugins_)
        all.push_back(&p->client());
    if (synth_)
        all.push_back(&synth_->client());
    if (player_)
        all.push_back(&player_->client());
    return all;
}

std::vector<std::pair<std::string, jack::ProcessTiming>> Rehearsal::process_timings() const {
    std::vector<std::pair<std::string, jack::ProcessTiming>> timings;
    for (const jack::Client* c : clients())
        timings.emplace_back(c->name(), c->process_timing());
    return timings;
}

std::set<std::string> Rehearsal::client_names() const {
    std::set<std::string> names;
    for (jack::Client* c : clients())
        names.insert(c->name());
    return names;
}

std::vector<std::string> Rehearsal::foreign_midi_outputs() const {
    std::set<std::string> ours = client_names();
    ours.insert(ignored_.begin(), ignored_.end());
    std::vector<std::string> found;
    for (const std::string& name :
         list_ports(observer_->handle(), JACK_DEFAULT_MIDI_TYPE, JackPortIsOutput))
        if (!ours.contains(client_of(name)))
            found.push_back(name);
    std::sort(found.begin(), found.end());
    return found;
}

std::vector<Connection> Rehearsal::connections() const {
    const std::set<std::string> ours = client_names();
    std::set<Connection> found;
    jack_client_t* handle = observer_->handle();
    for (const std::string& name : list_ports(handle, nullptr, 0)) {
        const std::string owner = client_of(name);
        if (!ours.contains(owner))
            continue;
        jack_port_t* port = jack_port_by_name(handle, name.c_str());
        if (port == nullptr)
            continue;
        const bool output = (jack_port_flags(port) & JackPortIsOutput) != 0;
        const char** others = jack_port_get_all_connections(handle, port);
        for (const char** o = others; o != nullptr && *o != nullptr; ++o) {
            if (ignored_.contains(client_of(*o)))
                continue;
            if (output)
                found.insert({name, *o});
            else
                found.insert({*o, name});
        }
        if (others != nullptr)
            jack_free(others);
    }
    return {found.begin(), found.end()};
}

Session Rehearsal::capture() const {
    Session now = session_;
    now.plugins.clear();
    for (const auto& instance : plugins_) {
        PluginEntry entry;
        entry.uri = instance->uri();
        entry.name = instance->client_name();
        for (const host::PortInfo& port : instance->ports())
            if (port.kind == host::PortKind::control && port.is_input() && !port.free_wheeling)
                entry.controls[port.symbol] = instance->control(port.index);
        entry.state = instance->save_state();
        entry.bypassed = instance->bypassed();
        now.plugins.push_back(std::move(entry));
    }
    now.connections = connections();
    if (const host::JackInstance* arm = robot())
        now.robot.mode = robot_mode_name(arm->control(rob::symbols::mode));
    if (synth_)
        now.synth.client_name = synth_->client_name();
    if (player_)
        now.player.client_name = player_->client().name();
    return now;
}

bool Rehearsal::server_alive() const {
    if (!observer_->alive())
        return false;
    for (jack::Client* c : clients())
        if (!c->alive())
            return false;
    return true;
}

std::string Rehearsal::server_problem() const {
    if (!observer_->alive())
        return observer_->shutdown_reason();
    for (jack::Client* c : clients())
        if (!c->alive())
            return c->name() + ": " + c->shutdown_reason();
    return {};
}

} // namespace duet::engine
