#pragma once

// A UR controller emulated on loopback, as duet-ursim runs it (the RTDE server, the control
// program's emulation, the dashboard and the real-time clock), that a test can kill and bring
// back on the same ports. Shared by the arm driver's tests and the robot plugin's.

#include "arm/rtde_link.hpp"
#include "robot/joints.hpp"
#include "robot/keyboard.hpp"
#include "robot/robot_model.hpp"
#include "rtde/arm_emulator.hpp"
#include "rtde/controller_clock.hpp"
#include "rtde/controller_server.hpp"
#include "rtde/dashboard_server.hpp"
#include "rtde/rtde_error.hpp"

#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace duet::arm::test {

class LoopbackController {
public:
    LoopbackController(const robot::RobotModel& model, const robot::Keyboard& keyboard,
                       const robot::Joints& start, std::uint16_t rtde_port = 0,
                       std::uint16_t script_port = 0, rtde::ClockStall stall = {},
                       std::uint64_t malformed_after = 0) {
        rtde::ControllerServerSettings s;
        s.port = rtde_port;
        s.malformed_after = malformed_after;
        // Ports given again (a controller coming back) may still be held for a moment: by a
        // client's connection attempt that the kernel bound to that very port as its own local
        // one (a TCP self-connect on loopback) until the client closes it. Try again a while.
        for (int attempt = 0;; ++attempt) {
            try {
                server_ = std::make_unique<rtde::ControllerServer>(s);
                emulator_ = std::make_unique<rtde::ArmEmulator>(
                    *server_, model, keyboard, start,
                    rtde::ArmEmulatorSettings{"127.0.0.1", {script_port}});
                break;
            } catch (const rtde::ConnectionError&) {
                emulator_.reset();
                server_.reset();
                if (attempt >= 100 || (rtde_port == 0 && script_port == 0))
                    throw;
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
            }
        }
        dashboard_ = std::make_unique<rtde::DashboardServer>(*emulator_);
        clock_ = std::make_unique<rtde::ControllerClock>(*server_, rtde::ClockHooks{}, stall);
    }
    ~LoopbackController() { kill(); }
    LoopbackController(const LoopbackController&) = delete;
    LoopbackController& operator=(const LoopbackController&) = delete;

    ControllerAddress address() const {
        return {"127.0.0.1", server_->port(), emulator_->script_port(), dashboard_->port()};
    }
    /// The controller's clock now (s, as its timestamp output).
    double time() const { return static_cast<double>(server_->cycle()) / server_->rate(); }
    rtde::ArmEmulatorStatus status() const { return emulator_->status(); }
    /// Keys the emulated hand struck or released since the last call (controller times).
    std::vector<robot::KeyEvent> keys() { return emulator_->take_key_events(); }
    /// A collision, as the controller would see one.
    void collide() { emulator_->inject_protective_stop("collision"); }
    /// The control program stopped on the controller (the pendant's or the dashboard's stop).
    void stop_program() { emulator_->stop_running_program("stopped on the teach pendant"); }
    void kill() {
        if (!server_)
            return;
        clock_->stop();
        dashboard_.reset();
        emulator_.reset();
        server_->stop();
        server_.reset();
    }

private:
    std::unique_ptr<rtde::ControllerServer> server_;
    std::unique_ptr<rtde::ArmEmulator> emulator_;
    std::unique_ptr<rtde::DashboardServer> dashboard_;
    std::unique_ptr<rtde::ControllerClock> clock_;
};

} // namespace duet::arm::test
