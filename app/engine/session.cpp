#include "engine/session.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace duet::engine {

SessionError::SessionError(const std::string& source, const std::string& problem)
    : std::runtime_error(source + ": " + problem), source_(source), problem_(problem) {}

namespace {

using json = nlohmann::ordered_json;

constexpr const char* kFormat = "duet-session";

const char* type_name(const json& value) {
    switch (value.type()) {
    case json::value_t::null:
        return "null";
    case json::value_t::boolean:
        return "true/false";
    case json::value_t::string:
        return "a string";
    case json::value_t::array:
        return "an array";
    case json::value_t::object:
        return "an object";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
        return "a number";
    default:
        return "something else";
    }
}

/// Reads the fields of one JSON object, naming each by its path in errors.
class Reader {
public:
    Reader(const json& object, std::string path, const std::string& source)
        : object_(object), path_(std::move(path)), source_(source) {}

    [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
        throw SessionError(source_, where(field) + ": " + problem);
    }

    const json& field(const std::string& name, json::value_t type, const char* expected) const {
        const auto it = object_.find(name);
        if (it == object_.end())
            fail(name, "missing");
        const bool number_wanted = type == json::value_t::number_float;
        const bool ok = number_wanted ? it->is_number() : it->type() == type;
        if (!ok)
            fail(name, std::string("expected ") + expected + ", found " + type_name(*it));
        return *it;
    }

    std::string string(const std::string& name) const {
        return field(name, json::value_t::string, "a string").get<std::string>();
    }
    bool boolean(const std::string& name) const {
        return field(name, json::value_t::boolean, "true or false").get<bool>();
    }
    /// An optional field: `fallback` when it is absent, else typed as boolean() requires.
    bool boolean_or(const std::string& name, bool fallback) const {
        return object_.contains(name) ? boolean(name) : fallback;
    }
    std::string string_or(const std::string& name, const std::string& fallback) const {
        return object_.contains(name) ? string(name) : fallback;
    }
    double number(const std::string& name, double low, double high) const {
        const double v = field(name, json::value_t::number_float, "a number").get<double>();
        if (!std::isfinite(v) || v < low || v > high)
            fail(name, "out of range (" + format(low) + " to " + format(high) + ")");
        return v;
    }
    double number_or(const std::string& name, double fallback, double low, double high) const {
        return object_.contains(name) ? number(name, low, high) : fallback;
    }
    Reader object(const std::string& name) const {
        return {field(name, json::value_t::object, "an object"), where(name), source_};
    }
    const json& array(const std::string& name) const {
        return field(name, json::value_t::array, "an array");
    }
    std::string where(const std::string& field) const {
        return path_.empty() ? field : path_ + "." + field;
    }
    const json& value() const { return object_; }
    const std::string& path() const { return path_; }

private:
    static std::string format(double v) {
        std::ostringstream out;
        out << v;
        return out.str();
    }
    const json& object_;
    std::string path_;
    const std::string& source_;
};

Reader element(const json& array, std::size_t i, const std::string& path,
               const std::string& source) {
    const std::string where = path + "[" + std::to_string(i) + "]";
    if (!array[i].is_object())
        throw SessionError(source, where + ": expected an object, found " + type_name(array[i]));
    return {array[i], where, source};
}

PluginEntry read_plugin(const Reader& r) {
    PluginEntry plugin;
    plugin.uri = r.string("uri");
    if (plugin.uri.empty())
        r.fail("uri", "empty");
    plugin.name = r.string("name");
    if (plugin.name.empty())
        r.fail("name", "empty");
    const Reader controls = r.object("controls");
    for (const auto& [symbol, value] : controls.value().items()) {
        if (!value.is_number())
            controls.fail(symbol, std::string("expected a number, found ") + type_name(value));
        const double v = value.get<double>();
        if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
            controls.fail(symbol, "not a finite single-precision number");
        plugin.controls[symbol] = static_cast<float>(v);
    }
    plugin.state = r.string("state");
    plugin.bypassed = r.boolean_or("bypassed", false);
    return plugin;
}

void check_port_name(const Reader& r, const std::string& field, const std::string& name) {
    const auto colon = name.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == name.size())
        r.fail(field, "'" + name + "' is not a full port name (client:port)");
}

Session read_session(const json& doc, const std::string& source) {
    if (!doc.is_object())
        throw SessionError(source, std::string("not a Duet session (the top level is ") +
                                       type_name(doc) + ", not an object)");
    const Reader top(doc, "", source);
    const auto format = doc.find("format");
    if (format == doc.end() || !format->is_string() || format->get<std::string>() != kFormat)
        throw SessionError(source, "not a Duet session (no \"format\": \"duet-session\")");
    const auto version = doc.find("version");
    if (version == doc.end() || !version->is_number_integer())
        top.fail("version", "missing or not a whole number");
    const auto v = version->get<std::int64_t>();
    if (v > Session::format_version)
        throw SessionError(source, "written by a newer Duet (session format version " +
                                       std::to_string(v) + "; this build reads up to version " +
                                       std::to_string(Session::format_version) + ")");
    if (v < 1)
        top.fail("version", "must be 1 or more, not " + std::to_string(v));

    Session session;
    const json& plugins = top.array("plugins");
    for (std::size_t i = 0; i < plugins.size(); ++i)
        session.plugins.push_back(read_plugin(element(plugins, i, "plugins", source)));
    for (std::size_t i = 0; i < session.plugins.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (session.plugins[i].name == session.plugins[j].name)
                throw SessionError(
                    source, "plugins[" + std::to_string(i) + "].name: '" + session.plugins[i].name +
                                "' is already the name of plugins[" + std::to_string(j) + "]");

    const json& connections = top.array("connections");
    for (std::size_t i = 0; i < connections.size(); ++i) {
        const Reader c = element(connections, i, "connections", source);
        Connection connection{c.string("source"), c.string("destination")};
        check_port_name(c, "source", connection.source);
        check_port_name(c, "destination", connection.destination);
        session.connections.push_back(std::move(connection));
    }

    const Reader player = top.object("player");
    session.player.enabled = player.boolean("enabled");
    session.player.client_name = player.string("client_name");
    session.player.melody = player.string("melody");
    session.player.drift = player.number("drift", 0.0, 0.5);
    session.player.drift_period_bars = player.number("drift_period_bars", 0.5, 1000.0);
    session.player.jitter = player.number("jitter", 0.0, 0.2);
    session.player.seed = static_cast<std::uint32_t>(player.number("seed", 0, 4294967295.0));
    if (player.value()["seed"].is_number_float() &&
        player.value()["seed"].get<double>() != static_cast<double>(session.player.seed))
        player.fail("seed", "not a whole number");
    session.player.accelerate_at_bar = player.number_or("accelerate_at_bar", 0.0, 0.0, 100000.0);
    session.player.accelerate_by = player.number_or("accelerate_by", 0.0, -0.5, 1.0);
    if (session.player.enabled && session.player.melody.empty())
        player.fail("melody", "empty, but the player is enabled");
    if (session.player.client_name.empty())
        player.fail("client_name", "empty");

    const Reader synth = top.object("synth");
    session.synth.enabled = synth.boolean("enabled");
    session.synth.client_name = synth.string("client_name");
    session.synth.soundfont = synth.string("soundfont");
    session.synth.connect_to_playback = synth.boolean("connect_to_playback");
    if (session.synth.client_name.empty())
        synth.fail("client_name", "empty");

    const Reader robot = top.object("robot");
    session.robot.mode = robot.string("mode");
    if (session.robot.mode != "simulation" && session.robot.mode != "emulator" &&
        session.robot.mode != "robot")
        robot.fail("mode", "'" + session.robot.mode + "' is not simulation, emulator or robot");
    session.robot.piano_port = robot.string_or("piano_port", {});

    const Reader keyboard = top.object("keyboard");
    session.keyboard.auto_connect = keyboard.boolean("auto_connect");
    session.keyboard.port = keyboard.string("port");
    return session;
}

json to_json(const Session& s) {
    json plugins = json::array();
    for (const PluginEntry& p : s.plugins) {
        json controls = json::object();
        for (const auto& [symbol, value] : p.controls)
            controls[symbol] = value;
        plugins.push_back({{"uri", p.uri},
                           {"name", p.name},
                           {"controls", controls},
                           {"state", p.state},
                           {"bypassed", p.bypassed}});
    }
    json connections = json::array();
    for (const Connection& c : s.connections)
        connections.push_back({{"source", c.source}, {"destination", c.destination}});
    return {{"format", kFormat},
            {"version", Session::format_version},
            {"plugins", plugins},
            {"connections", connections},
            {"player",
             {{"enabled", s.player.enabled},
              {"client_name", s.player.client_name},
              {"melody", s.player.melody},
              {"drift", s.player.drift},
              {"drift_period_bars", s.player.drift_period_bars},
              {"jitter", s.player.jitter},
              {"seed", s.player.seed},
              {"accelerate_at_bar", s.player.accelerate_at_bar},
              {"accelerate_by", s.player.accelerate_by}}},
            {"synth",
             {{"enabled", s.synth.enabled},
              {"client_name", s.synth.client_name},
              {"soundfont", s.synth.soundfont},
              {"connect_to_playback", s.synth.connect_to_playback}}},
            {"robot", {{"mode", s.robot.mode}, {"piano_port", s.robot.piano_port}}},
            {"keyboard", {{"auto_connect", s.keyboard.auto_connect}, {"port", s.keyboard.port}}}};
}

} // namespace

Session Session::parse(std::string_view text, const std::string& source) {
    const json doc = json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded())
        throw SessionError(source, "corrupt: not a JSON document");
    return read_session(doc, source);
}

Session Session::load(const std::filesystem::path& path) {
    const std::string source = path.string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw SessionError(source, "a folder, not a session file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw SessionError(source, "cannot open the session file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw SessionError(source, "cannot read the session file");
    return parse(text.str(), source);
}

std::string Session::dump() const {
    return to_json(*this).dump(2) + "\n";
}

void Session::save(const std::filesystem::path& path) const {
    const std::string source = path.string();
    const std::string text = dump();
    const std::filesystem::path dir =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    std::string temp = (dir / ("." + path.filename().string() + ".XXXXXX")).string();
    const int fd = mkstemp(temp.data());
    if (fd < 0)
        throw SessionError(source, "cannot create a temporary file beside it");
    std::size_t written = 0;
    bool ok = true;
    while (ok && written < text.size()) {
        const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
        if (n < 0)
            ok = errno == EINTR;
        else
            written += static_cast<std::size_t>(n);
    }
    ok = ok && fchmod(fd, 0644) == 0 && fsync(fd) == 0;
    ok = (::close(fd) == 0) && ok;
    if (!ok || std::rename(temp.c_str(), path.c_str()) != 0) {
        std::remove(temp.c_str());
        throw SessionError(source, "cannot write the session file");
    }
}

float robot_mode_value(const std::string& mode) {
    if (mode == "emulator")
        return 1.0f;
    if (mode == "robot")
        return 2.0f;
    return 0.0f;
}

std::string robot_mode_name(float value) {
    if (value == 1.0f)
        return "emulator";
    if (value == 2.0f)
        return "robot";
    return "simulation";
}

} // namespace duet::engine
