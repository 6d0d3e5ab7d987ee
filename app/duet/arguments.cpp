#include "arguments.hpp"

#include <algorithm>
#include <cstdlib>

namespace duet::app {

const char* const usage = R"(usage: duet [SESSION.json] [options]        the rehearsal window
       duet --headless --session FILE [options]
       duet --headless --demo [options]

Opens a rehearsal session on JACK (starting a server when none runs: on the sound card, or on the
dummy backend when there is none). Without --headless it opens the rehearsal window: a new
session for a pianist at a keyboard, or SESSION, or the demo. Under a session manager (NSM_URL
set), the manager says which session to open and where to save it.

  --session FILE       the session to open (JSON, as the window saves it)
  --demo               the demo session: the bundled melody through the player into the
                       accompanist, chords to the synth and the meter, cues to the robot in
                       simulation; the window starts the player at once; headless, it plays the
                       melody to its end and writes the take
  --melody FILE        the demo's melody (default: the bundled Ode to Joy)
  --headless           no window: play the session and exit
  --seconds N          stop after N seconds (headless default: when the melody and its last
                       chord have sounded; without a player, until interrupted). With
                       --screenshot: how long to run before taking it (default 3)
  --take DIR           headless: record the take into DIR (take.mid, take.json, take.wav;
                       default for the demo: ./duet-take); without a take, a session outlives the
                       JACK server: when the server returns, the session is reopened as it was
  --loop               headless: the player plays the melody again, in tempo, a bar's rest
                       after its last bar (a rehearsal loop, and the soak's player); with
                       --seconds, no playback begins
                       once they are up and the one playing goes to its end
  --save-session FILE  headless: on the way out, save the session as it is then
  --screenshot FILE    open the window, run --seconds, write a PNG of it to FILE and exit
  --server NAME        the JACK server's name (default: the default server)
  --backend B          when starting a server: auto (default), alsa or dummy
  --no-start-server    join a running server only
  --name-suffix S      append S to the session's client names and the helper clients' (to run
                       several at once)
)";

namespace {
const std::vector<std::string> with_value = {"--session", "--melody",       "--seconds",
                                             "--take",    "--save-session", "--server",
                                             "--backend", "--name-suffix",  "--screenshot"};
const std::vector<std::string> flag_names = {"--headless",        "--demo", "--loop",
                                             "--no-start-server", "--help", "-h"};
} // namespace

bool Arguments::has(const std::string& name) const {
    return values.contains(name) || std::find(flags.begin(), flags.end(), name) != flags.end();
}

std::optional<std::string> Arguments::value(const std::string& name) const {
    const auto it = values.find(name);
    return it == values.end() ? std::nullopt : std::optional(it->second);
}

double Arguments::seconds() const {
    const auto s = value("--seconds");
    if (!s)
        return 0.0;
    char* end = nullptr;
    const double seconds = std::strtod(s->c_str(), &end);
    if (end == s->c_str() || *end != '\0' || !(seconds > 0.0))
        throw UsageError("--seconds: a positive number, not '" + *s + "'");
    return seconds;
}

Arguments Arguments::parse(int argc, char** argv) {
    Arguments args;
    std::optional<std::string> file;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (std::find(with_value.begin(), with_value.end(), a) != with_value.end()) {
            if (i + 1 >= argc)
                throw UsageError(a + " needs a value");
            args.values[a] = argv[++i];
        } else if (std::find(flag_names.begin(), flag_names.end(), a) != flag_names.end()) {
            args.flags.push_back(a);
        } else if (!a.empty() && a[0] != '-' && !file) {
            file = a;
        } else {
            throw UsageError("unknown argument '" + a + "'");
        }
    }
    if (file && args.has("--session"))
        throw UsageError("give the session either as --session FILE or as FILE, not both");
    if (file)
        args.values["--session"] = *file;
    if (args.has("--demo") && args.has("--session"))
        throw UsageError("give either a session or --demo, not both");
    return args;
}

} // namespace duet::app
