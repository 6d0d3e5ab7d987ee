// duet-ursim: a UR controller without the arm. Speaks RTDE on 30004 and runs Duet's control
// program, sent as text to 30002 or 30003, on a simulated UR5, with a clock at 125 or 500 Hz, and
// answers the dashboard server's commands on 29999.
// Flags inject the faults Duet must survive.
#include "args.hpp"
#include "paths/paths.hpp"
#include "robot/keyboard.hpp"
#include "robot/keyboard_file.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "rtde/arm_emulator.hpp"
#include "rtde/controller_clock.hpp"
#include "rtde/controller_server.hpp"
#include "rtde/dashboard_server.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>

namespace {

constexpr const char* kUsage = R"(usage: duet-ursim [OPTIONS]

A UR controller emulator: RTDE (protocol versions 1 and 2) on --port, Duet's control program
accepted as text on --script-port and --realtime-port and run on a simulated UR5 (servoj lag,
watchdog, protective stop on a limit violation), and the dashboard server's commands on
--dashboard-port (unlock protective stop, safetystatus, programState, stop, ...). Prints one line
once it listens:
  duet-ursim: listening on ADDRESS rtde PORT scripts PORT PORT rate HZ dashboard PORT

options:
  --address A        address to listen on (default 127.0.0.1: loopback only)
  --port P           RTDE port (default 30004; 0: any free port)
  --script-port P    secondary script port (default 30002; 0: any free port)
  --realtime-port P  real-time script port (default 30003; 0: any free port)
  --dashboard-port P dashboard server port (default 29999; 0: any free port)
  --rate HZ          125 (a CB3, controller 3.15) or 500 (an e-Series, controller 5.11)
  --urdf FILE        the arm (default: the bundled UR5)
  --keyboard FILE    keyboard calibration (default: the built-in one)
faults:
  --drop-after N     close each RTDE connection N cycles after it started
  --malformed N      send each RTDE connection a malformed package N cycles after it started
  --stall-at N       the cycle at which --stall-ms strikes (default 250)
  --stall-ms MS      the clock stops for MS ms once (no cycles, no packages)
  --delay-ms MS      every answer to a setup request waits MS ms first
)";

std::atomic<bool> quit{false};

extern "C" void on_signal(int) {
    quit = true;
}

int run(int argc, char** argv) {
    using namespace duet;
    const cli::Args args(std::span<char* const>(argv + 1, static_cast<std::size_t>(argc - 1)),
                         {"--address", "--port", "--script-port", "--realtime-port", "--rate",
                          "--dashboard-port", "--urdf", "--keyboard", "--drop-after", "--malformed",
                          "--stall-at", "--stall-ms", "--delay-ms"},
                         {"--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (!args.positional().empty())
        throw cli::UsageError("unexpected argument '" + args.positional().front() + "'");
    const double rate = args.number_or("--rate", 125, 125, 500);
    if (rate != 125 && rate != 500)
        throw cli::UsageError("--rate must be 125 or 500");
    const auto port = [&](std::string_view option, double fallback) {
        return static_cast<std::uint16_t>(args.number_or(option, fallback, 0, 65535));
    };
    const auto cycles = [&](std::string_view option, double fallback) {
        return static_cast<std::uint64_t>(args.number_or(option, fallback, 0, 1e12));
    };
    const std::uint64_t stall_at = cycles("--stall-at", 250);
    const auto stall = std::chrono::milliseconds(cycles("--stall-ms", 0));

    const std::filesystem::path urdf = args.value("--urdf")
                                           ? std::filesystem::path(*args.value("--urdf"))
                                           : paths::resource_path("robot/ur5.urdf");
    const robot::RobotModel model = robot::RobotModel::from_file(urdf);
    robot::KeyboardCalibration calibration;
    if (args.value("--keyboard"))
        calibration = robot::read_keyboard_file(*args.value("--keyboard"));
    robot::Kinematics kinematics(model);
    const robot::Keyboard keyboard(calibration, kinematics);

    rtde::ControllerServerSettings settings;
    settings.address = args.value_or("--address", "127.0.0.1");
    settings.port = port("--port", 30004);
    settings.version =
        rate == 125 ? rtde::ControllerVersion{3, 15, 7, 106} : rtde::ControllerVersion{5, 11, 0, 0};
    settings.answer_delay = std::chrono::milliseconds(cycles("--delay-ms", 0));
    settings.drop_after = cycles("--drop-after", 0);
    settings.malformed_after = cycles("--malformed", 0);
    rtde::ControllerServer server(settings);
    rtde::ArmEmulator emulator(
        server, model, keyboard, calibration.reference_pose,
        {settings.address, {port("--script-port", 30002), port("--realtime-port", 30003)}});

    rtde::DashboardServer dashboard(
        emulator, {settings.address, port("--dashboard-port", 29999), settings.version});

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::printf("duet-ursim: listening on %s rtde %u scripts %u %u rate %d dashboard %u\n",
                settings.address.c_str(), server.port(), emulator.script_port(0),
                emulator.script_port(1), static_cast<int>(rate), dashboard.port());
    std::fflush(stdout);

    std::string last_stop;
    rtde::ClockHooks hooks;
    hooks.before_stall = [&](std::uint64_t cycle) {
        std::printf("duet-ursim: stalling %lld ms at cycle %llu\n",
                    static_cast<long long>(stall.count()), static_cast<unsigned long long>(cycle));
        std::fflush(stdout);
    };
    hooks.after_cycle = [&](std::uint64_t) {
        const rtde::ArmEmulatorStatus status = emulator.status();
        if (status.last_stop != last_stop) {
            last_stop = status.last_stop;
            std::printf("duet-ursim: program stopped: %s\n", last_stop.c_str());
            std::fflush(stdout);
        }
    };
    rtde::ControllerClock clock(server, std::move(hooks), {stall_at, stall});
    while (!quit.load())
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    clock.stop();
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const duet::cli::UsageError& e) {
        std::fprintf(stderr, "duet-ursim: %s\n\n%s", e.what(), kUsage);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "duet-ursim: %s\n", e.what());
        return 1;
    }
}
