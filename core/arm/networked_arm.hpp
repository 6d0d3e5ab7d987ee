#pragma once

#include "arm/arm_mode.hpp"
#include "arm/embedded_controller.hpp"
#include "arm/link_state.hpp"
#include "arm/reconnect_backoff.hpp"
#include "arm/rtde_link.hpp"
#include "robot/robot_controller.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace duet::arm {

class ArmDriver;

/// The arm driven over RTDE (the emulator in process, or a UR controller) as a state machine:
/// ArmDriver's control thread makes one for a mode and calls step() until the mode changes. It
/// owns the link, its back-off and the plan's controller, and is in one LinkState at a time; each
/// state has a handler that does one turn of that state's work and returns the next state, every
/// change announced with its reason through the driver's set_state().
///
/// - Starting: nothing tried yet; the first attempt is made without being asked (unless the
///   emergency stop is engaged).
/// - Connecting: the attempt (connect, start the control program); it runs in the step that
///   decided on it, and ends Running or, failed, Reconnecting or Disconnected.
/// - Reconnecting / Disconnected: no connection; the next attempt when the back-off's delay has
///   passed (with auto-reconnect) or on a reset.
/// - Running: one plan cycle per controller state (catching up the cycles missed), its servo
///   target sent; the safety limiter's fault stops it (Fault).
/// - Fault: the limiter's fault (the plan keeps the arm held) or the control program stopped on
///   the controller; a reset starts again.
/// - ProtectiveStop: the controller's; a reset unlocks it through the dashboard, and the program
///   restarts once the controller reports normal again.
/// - EmergencyStop: stopj sent at once when connected, nothing more to the arm; its release
///   restarts the program, or, unconnected, makes the attempt if one is due and else is
///   Disconnected.
///
/// In every connected state an emergency stop comes first, then a protective stop the controller
/// reports, and a connection that stalls is lost (counted, with back-off). A connection found
/// gone is counted lost when a plan was driving the arm (Running, the limiter's Fault); in the
/// other states the state stays until the next attempt.
class NetworkedArm {
public:
    /// Makes the emulator (Emulator mode) or takes the robot's address (Robot mode); connects in
    /// the first step. Throws like the emulator and the link do.
    NetworkedArm(ArmDriver& driver, ArmMode mode, double rate);
    /// Closes the link, stopping the arm (the stop command) when connected.
    ~NetworkedArm();
    NetworkedArm(const NetworkedArm&) = delete;
    NetworkedArm& operator=(const NetworkedArm&) = delete;

    /// One turn of the current state's work (it may wait a little, or connect). False when the
    /// robot's address changed: the driver starts again there.
    bool step();
    LinkState state() const noexcept { return state_; }

private:
    static RtdeLinkSettings link_settings(ArmDriver& driver, ArmMode mode, double rate,
                                          std::optional<EmbeddedController>& emulator);
    LinkState handle(LinkState state);

    // The handlers, one per state.
    /// Starting, Reconnecting and Disconnected; also what every connected state's handler does
    /// once it finds the link gone: the loss counted (when a plan was driving the arm), then a
    /// short wait for the next attempt, or the decision to make it (Connecting).
    LinkState unconnected();
    LinkState connecting();
    /// What takes over in every connected state but the emergency stop's, in this order: a
    /// lost link, a stalled one, the emergency stop, the controller's protective stop (each
    /// with a fresh state); nullopt when none does.
    std::optional<LinkState> taken_over();
    LinkState running();
    LinkState fault();
    LinkState protective_stop();
    LinkState emergency_stop();

    // What several states do.
    /// Connected: moves to the controller's newest state; false when none came.
    bool poll();
    /// No state came: lost when it has been too long, else the same state after a short wait.
    LinkState stalled();
    /// The emergency stop while connected: stopj, the plan dropped.
    LinkState stop_now();
    /// The controller reports a protective stop: the plan dropped; a reset unlocks it.
    LinkState protective_stopped();
    /// Starts the control program again on this connection; lost when it cannot.
    LinkState restart_program();
    /// One plan cycle (and those missed) at the newest state's time, its target sent; cues go to
    /// `cued` (dropped when null). False when the target could not be sent (the connection is
    /// gone: handled as lost next time round).
    bool plan_cycle(robot::RobotController* cued);
    /// Starts the control program and a new plan, and is Running.
    LinkState restart(const std::string& why, bool new_connection);
    /// The connection failed or broke: counted, the next attempt scheduled.
    LinkState lose(const std::string& why);
    /// Announces the change to `next` (or a new reason for staying) and returns `next`.
    LinkState go(LinkState next, std::string_view why);
    std::string endpoint() const;

    ArmDriver& driver_;
    const ArmMode mode_;
    std::optional<EmbeddedController> emulator_;
    const RtdeLinkSettings link_settings_;
    RtdeLink link_;
    ReconnectBackoff backoff_;
    std::unique_ptr<robot::RobotController> controller_;
    LinkState state_ = LinkState::Starting;

    bool attempted_ = false;  ///< the first attempt is made without being asked
    double retry_at_ = 0.0;   ///< now() of the next attempt (with auto-reconnect)
    double last_state_ = 0.0; ///< now() when the controller's last state came
    // The plan runs on the controller's clock: cycle times are its timestamps (they count its
    // cycles) plus time_base_, fixed when the program starts, so a late wake-up of the control
    // thread shifts no target. Cues and keys convert through the same time_base_.
    double time_base_ = 0.0;     ///< now() − the controller's timestamp, when the program started
    double planned_until_ = 0.0; ///< the controller timestamp of the last cycle planned

    // This step's inputs.
    bool estop_ = false; ///< the emergency stop, as this step read it
    bool reset_ = false; ///< a reset asked for, taken with the controller's newest state
    double t_ = 0.0;     ///< the plan's time of the controller's newest state
};

} // namespace duet::arm
