#pragma once

#include "arm/arm_mode.hpp"
#include "arm/link_state.hpp"
#include "arm/rtde_link.hpp"
#include "robot/keyboard.hpp"
#include "robot/motion_planner.hpp"
#include "robot/robot_controller.hpp"
#include "robot/robot_model.hpp"
#include "robot/safety_fault.hpp"
#include "robot/simulated_arm.hpp"
#include "rt/spsc_ring.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include <semaphore.h>

namespace duet::arm {

/// How the ArmDriver drives the arm.
struct ArmDriverSettings {
    ArmMode mode = ArmMode::Simulation;
    /// The control rate in simulation and of the emulator: 125 Hz (a CB3) or 500 Hz (an
    /// e-Series). A robot's own rate is read from its controller version.
    double rate = 125.0;
    /// The control loop's settings; `period` is set from the rate, and the servo's lookahead
    /// and gain from `link`.
    robot::ControllerSettings control;
    /// The robot's address (robot mode) and the control program's servo and watchdog settings.
    RtdeLinkSettings link;
    /// Reconnect by itself, with back-off, after a failed or broken connection; otherwise wait
    /// for request_reset().
    bool auto_reconnect = true;
    double backoff_initial = 0.25; ///< s before the first retry
    double backoff_maximum = 8.0;  ///< s at most between retries
    /// A connection that brings no state for this long (s) counts as broken.
    double stall_timeout = 0.5;
    std::size_t cue_capacity = 256;  ///< cues waiting for the control thread
    std::size_t key_capacity = 1024; ///< key events waiting for the consumer
};

/// A new controller address, passed by value through a ring (so a real-time thread may send it).
struct AddressRequest {
    std::array<char, 128> host{}; ///< NUL-terminated
    std::uint16_t rtde_port = 30004;
    std::uint16_t script_port = 30002;
    std::uint16_t dashboard_port = 29999;

    /// The request for `address`; false when the host name does not fit.
    static bool from(const ControllerAddress& address, AddressRequest& out) noexcept;
    ControllerAddress address() const;
};

/// A snapshot of what the driver is doing, read without locking.
struct ArmStatus {
    ArmMode mode = ArmMode::Simulation;
    LinkState state = LinkState::Starting;
    robot::SafetyFault fault = robot::SafetyFault::None;
    std::array<double, 6> q{};  ///< rad: the arm's joints (the simulation's, or actual_q)
    double required_lead = 0.0; ///< s: the cue lead the accompanist must give
    double period = 0.0;        ///< s: the control period in use
    /// s: now() − the controller's timestamp when its last state arrived (0 in simulation)
    double controller_offset = 0.0;
    std::uint64_t connections = 0;        ///< connections that reached Running
    std::uint64_t failed_connections = 0; ///< attempts that failed, and connections lost
    std::uint64_t cues = 0;               ///< cues planned
    std::uint64_t cues_dropped = 0;       ///< cues refused (no room, not running, planner full)
    std::uint64_t cycles = 0;             ///< control cycles run while Running
    std::uint64_t targets_sent = 0;       ///< servo targets sent to a controller
    std::uint64_t keys_dropped = 0;       ///< key events lost because the consumer was late
    /// Key events popped after the period they were due in, on the host's clock: the control
    /// thread computed them too late for it (a loaded machine), and they went out a period late.
    std::uint64_t keys_late = 0;
    /// Retimes that moved their stroke (wholly or as far as its move allowed), those that came
    /// too late for it (the stroke kept its time), and those that named no planned stroke (its
    /// cue was refused, or the ring was full).
    std::uint64_t retimes = 0;
    std::uint64_t retimes_refused = 0;
    std::uint64_t retimes_unknown = 0;
};

/// A cue on its way to the control thread, with the time it arrived (now()'s clock; −∞: at once).
/// A retime (`retimes` finite) gives the stroke due at `retimes` the new time `cue.sound_time`.
struct PostedCue {
    robot::Cue cue;
    double arrival = 0.0;
    double retimes = std::numeric_limits<double>::quiet_NaN();
};

/// Drives the arm from its own control thread, in one of three modes: the built-in simulated arm
/// (no network), Duet's controller emulator in process, or a UR controller — the last two over
/// RTDE with the same RtdeLink. Each control period it plans with a robot::RobotController and
/// sends the servo target; connections that fail or break are retried with back-off, an
/// emergency stop stops the arm at once (stopj on a controller, the limiter's stop in
/// simulation), a protective stop waits for a reset.
///
/// The real-time side — post_cue(), pop_key(), post_advance(), the requests and status() — never
/// allocates, locks or blocks: one producer thread for cues and requests, one consumer for keys.
/// Times are the driver's clock, now(): s since the driver was made, on the steady clock, or on
/// a clock the host steps (the host's clock: request_host_clock(), request_free_wheel()).
///
/// On the host's clock the simulation's control cycles fall on a grid of periods that starts
/// where the clock started and is re-anchored, whenever the arm is at rest (no stroke planned,
/// the simulated joints within 1e-6 rad of their target), on the arrival of the next cue: the
/// cycle that takes it runs at its arrival. The cycles' phase, and so every key, then follows
/// from the cues alone, whenever and however often the host started the clock (docs/
/// robot-motion.md, "The clock, live and offline"). A cue is taken at the first cycle at or
/// after its arrival; a cycle at t runs once the host has posted a target beyond t.
class ArmDriver {
public:
    /// Measures the stroke lead of each rate once, here. Throws std::invalid_argument for unusable
    /// settings. The thread starts with start().
    ArmDriver(const robot::RobotModel& model, const robot::Keyboard& keyboard,
              ArmDriverSettings settings);
    /// Stops the thread, and with it the arm (see stop()).
    ~ArmDriver();
    ArmDriver(const ArmDriver&) = delete;
    ArmDriver& operator=(const ArmDriver&) = delete;

    /// Starts the control thread (once).
    void start();
    /// Stops the arm (the stop command to a controller) and the control thread. Repeatable.
    void stop() noexcept;
    /// Called with each change of state and its reason, from the control thread.
    void on_change(std::function<void(LinkState, std::string_view)> callback);

    // The real-time side.
    double now() const noexcept;
    /// A cue to plan: false when the ring is full. On the host's clock it is taken at the first
    /// control cycle at or after `arrival` (now()'s clock); on the steady clock, at the next.
    bool post_cue(const robot::Cue& cue,
                  double arrival = -std::numeric_limits<double>::infinity()) noexcept;
    /// A new time for a stroke cued before (robot::MotionPlanner::retime): the one due at
    /// `intended` now sounds at `sound_time`. Taken in order with the cues; false when the ring
    /// is full.
    bool post_retime(double intended, double sound_time,
                     double arrival = -std::numeric_limits<double>::infinity()) noexcept;
    /// The oldest key event the hand caused (time in now()'s clock); false when there is none.
    /// On the host's clock the consumer pops each period's keys before it posts the period's
    /// end (post_advance, advance_to): a key whose time is before the end of the period before
    /// last came too late for its period, and is counted (ArmStatus::keys_late).
    bool pop_key(robot::KeyEvent& event) noexcept {
        const auto next = keys_.try_pop();
        if (!next)
            return false;
        event = *next;
        if (event.time < overdue_before_.load(std::memory_order_relaxed) - 1e-9)
            keys_late_.fetch_add(1, std::memory_order_relaxed);
        return true;
    }
    /// The host's clock, live: in simulation, the control cycles run when the host's periods
    /// ask for them (post_advance) rather than on the steady clock, so that they fall where
    /// they fall offline. Only the simulation: a real or emulated controller keeps real time.
    /// The simulation restarts at each switch, at now().
    void request_host_clock(bool on) noexcept { host_clock_requested_.store(on); }
    /// Whether the simulation runs on a clock the host steps now (its clock, or free-wheeling).
    bool host_clocked() const noexcept { return stepping_.load(); }
    /// The host's clock, live: asks the control thread to run the cycles up to time `t` (now()'s
    /// clock; the end of the host's period), and returns at once. The thread runs them as soon
    /// as it can, up to the latest `t` posted, never past it. Ignored until host_clocked().
    void post_advance(double t) noexcept;
    /// Free-wheeling: a host running faster than real time (an offline render, JACK's
    /// freewheel) asks for it. The arm is then always the simulation, whatever the mode asked
    /// (no real arm follows a clock that is not real time), on a clock the host steps
    /// (advance_to) rather than the steady clock, so that it runs as fast as it computes and
    /// comes out the same every time. The simulation restarts at each switch, at now().
    void request_free_wheel(bool on) noexcept { free_wheel_requested_.store(on); }
    /// Whether the simulation runs free-wheeling now (on the stepped clock, the host waiting).
    bool free_wheeling() const noexcept { return free_wheeling_.load(); }
    /// Waits (at most `timeout` s) for the switch to free-wheeling asked for; now() is then the
    /// stepped clock's start. False when it did not come (none asked, the driver stopped).
    bool await_free_wheel(double timeout = 2.0) noexcept;
    /// Free-wheeling: runs the simulation's control cycles up to time `t` (now()'s clock) and
    /// returns once they have run, now() being `t`. False when they did not run within
    /// `timeout` s (not free-wheeling, the driver stopped). It blocks: for a free-wheeling host
    /// only.
    bool advance_to(double t, double timeout = 2.0) noexcept;
    void set_emergency_stop(bool engaged) noexcept { estop_.store(engaged); }
    /// Clears a fault or a protective stop, or retries a connection now.
    void request_reset() noexcept { reset_.store(true); }
    void request_mode(ArmMode mode) noexcept { requested_mode_.store(static_cast<int>(mode)); }
    /// Simulation and emulator rate: 125 or 500 (other values are ignored).
    void request_rate(double rate) noexcept;
    void set_auto_reconnect(bool on) noexcept { auto_reconnect_.store(on); }
    /// servoj's lookahead time (s) and gain, for every mode: the stroke lead is measured again and
    /// the arm restarts with them. Unusable values (outside 0.03–0.2 s and 100–2000, or a stroke
    /// that then sounds no note) are refused, saying why, and the last good ones kept.
    void request_servo(double lookahead_time, double gain) noexcept;
    /// A new robot address: false when the ring of requests is full.
    bool request_address(const AddressRequest& request) noexcept {
        return addresses_.try_push(request);
    }
    ArmStatus status() const noexcept;

    /// The reason given with the last change of state (not real-time).
    std::string message() const;
    /// The robot address in use (not real-time).
    ControllerAddress address() const;

private:
    // The networked modes' state machine works the driver's rings, status and settings.
    friend class NetworkedArm;

    void control_loop();
    /// `stepped`: on the clock the host steps (post_advance, advance_to); `blocking`: the host
    /// waits for each step (free-wheeling).
    void run_simulation(double rate, bool stepped, bool blocking);
    /// Whether the simulation is to run on the host's clock (free-wheeling or asked for).
    bool stepped_requested() const noexcept;
    /// Marks `t` as the end of the host's latest period (for the late keys' count).
    void note_target(double t) noexcept;
    /// Steps a NetworkedArm (networked_arm.hpp) until the mode, or the robot's address, changes.
    void run_networked(ArmMode mode, double rate);
    /// The mode the control loop runs: the simulation while free-wheeling, else the one asked.
    ArmMode effective_mode() const noexcept;
    bool mode_changed(ArmMode mode, double rate) noexcept;
    void measure_stroke_leads();
    bool servo_changed() const noexcept;
    /// Takes requested servo settings (re-measuring the stroke leads); throws, keeping the last
    /// good ones, when they are unusable.
    void apply_servo_request();
    void set_state(LinkState state, std::string_view why);
    void publish_joints(const robot::Joints& q) noexcept;
    /// Takes the address requests waiting; true when the address changed.
    bool take_address_requests();
    robot::ControllerSettings control_settings(double period) const;
    /// control_settings() with the transport's cycle of delay in the stroke lead.
    robot::ControllerSettings networked_settings(double period) const;
    /// Hands the cues waiting to `controller` at time `t`, or counts them dropped when null.
    void drain_cues(robot::RobotController* controller, double t) noexcept;
    /// drain_cues() of the cues that have arrived by `t` (the host's clock).
    void drain_arrived_cues(robot::RobotController* controller, double t) noexcept;
    /// The next cue waiting (held by the control thread once looked at), or null.
    const PostedCue* next_cue() noexcept;
    /// Hands `cue` to `controller` at `t`, or counts it dropped.
    void take_cue(robot::RobotController* controller, const PostedCue& cue, double t) noexcept;
    void push_key(const robot::KeyEvent& event) noexcept;
    void wait(std::chrono::microseconds time) const noexcept;

    const robot::RobotModel model_;
    const robot::Keyboard keyboard_;
    ArmDriverSettings settings_;
    std::map<double, double> stroke_leads_; ///< period → measured stroke lead (made up front)
    const std::chrono::steady_clock::time_point epoch_;
    /// s added to the steady clock's time since epoch_: where free-wheeling left the clock.
    std::atomic<double> steady_offset_{0.0};

    rt::SpscRing<PostedCue> cues_;
    std::optional<PostedCue> held_cue_; ///< popped by the control thread, not yet due
    rt::SpscRing<robot::KeyEvent> keys_;
    rt::SpscRing<AddressRequest> addresses_;
    std::atomic<bool> estop_{false};
    std::atomic<bool> reset_{false};
    std::atomic<bool> auto_reconnect_;
    std::atomic<int> requested_mode_;
    std::atomic<double> requested_rate_;
    std::atomic<double> requested_lookahead_;
    std::atomic<double> requested_gain_;

    // Status, written by the control thread.
    std::atomic<int> mode_;
    std::atomic<int> state_{static_cast<int>(LinkState::Starting)};
    std::atomic<int> fault_{0};
    std::array<std::atomic<double>, 6> q_{};
    std::atomic<double> required_lead_{0.0};
    std::atomic<double> period_{0.0};
    std::atomic<double> controller_offset_{0.0};
    std::atomic<std::uint64_t> connections_{0}, failed_connections_{0}, cues_taken_{0},
        cues_dropped_{0}, cycles_{0}, targets_sent_{0}, keys_dropped_{0}, keys_late_{0},
        retimes_{0}, retimes_refused_{0}, retimes_unknown_{0};

    mutable std::mutex mutex_; // guards message_, address_, on_change_
    std::string message_;
    ControllerAddress address_;
    std::function<void(LinkState, std::string_view)> on_change_;

    // The host's clock: the host asks (free_wheel_requested_, host_clock_requested_); the
    // control thread switches (stepping_, and free_wheeling_ when the host waits) and runs the
    // cycles up to each target the host posts, by number.
    std::atomic<bool> free_wheel_requested_{false};
    std::atomic<bool> host_clock_requested_{false};
    std::atomic<bool> stepping_{false};
    std::atomic<bool> free_wheeling_{false};
    /// The ends of the host's last two periods, as it posted them (the producer's; −∞ before).
    std::atomic<double> latest_target_{-std::numeric_limits<double>::infinity()};
    std::atomic<double> overdue_before_{-std::numeric_limits<double>::infinity()};
    std::atomic<double> stepped_now_{0.0};
    std::atomic<double> step_target_{0.0};
    std::atomic<std::uint64_t> steps_asked_{0}, steps_done_{0};
    sem_t step_asked_{}, step_done_{}; ///< posted with each step asked and each step done

    std::atomic<bool> quit_{false};
    std::thread thread_;
};

} // namespace duet::arm
