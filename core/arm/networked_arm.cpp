#include "arm/networked_arm.hpp"

#include "arm/arm_driver.hpp"
#include "robot/kinematics.hpp"
#include "rtde/dashboard_client.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

namespace duet::arm {
namespace {

/// Controller cycles the plan catches up at most in one go (more were missed: the plan jumps).
constexpr int kMaxCatchUpCycles = 25;

} // namespace

RtdeLinkSettings NetworkedArm::link_settings(ArmDriver& driver, ArmMode mode, double rate,
                                             std::optional<EmbeddedController>& emulator) {
    RtdeLinkSettings settings = driver.settings_.link;
    if (mode == ArmMode::Emulator) {
        robot::Kinematics kinematics(driver.model_);
        const robot::Joints start = robot::chord_hover_pose(
            kinematics, driver.keyboard_, music::Chord::C, driver.settings_.control.stroke.hover);
        emulator.emplace(driver.model_, driver.keyboard_, start, rate);
        settings.address = emulator->address();
    } else {
        driver.take_address_requests();
        settings.address = driver.address();
    }
    return settings;
}

NetworkedArm::NetworkedArm(ArmDriver& driver, ArmMode mode, double rate)
    : driver_(driver), mode_(mode), link_settings_(link_settings(driver, mode, rate, emulator_)),
      link_(link_settings_),
      backoff_(driver.settings_.backoff_initial, driver.settings_.backoff_maximum) {}

NetworkedArm::~NetworkedArm() {
    link_.close(true);
}

bool NetworkedArm::step() {
    if (mode_ == ArmMode::Robot && driver_.take_address_requests())
        return false; // start again at the new address
    estop_ = driver_.estop_.load();
    reset_ = false;
    if (emulator_)
        for (robot::KeyEvent e : emulator_->take_key_events()) {
            e.time += time_base_;
            driver_.push_key(e);
        }
    state_ = handle(state_);
    // The attempt decided on is made at once, in the same step.
    if (state_ == LinkState::Connecting)
        state_ = handle(state_);
    return true;
}

LinkState NetworkedArm::handle(LinkState state) {
    switch (state) {
    case LinkState::Starting:
    case LinkState::Reconnecting:
    case LinkState::Disconnected:
        return unconnected();
    case LinkState::Connecting:
        return connecting();
    case LinkState::Running:
        return running();
    case LinkState::Fault:
        return fault();
    case LinkState::ProtectiveStop:
        return protective_stop();
    case LinkState::EmergencyStop:
        return emergency_stop();
    }
    return unconnected();
}

LinkState NetworkedArm::unconnected() {
    LinkState state = state_;
    // A plan was driving the arm (Running, or held by the limiter's fault): the connection is lost.
    if (controller_)
        state = lose("lost the connection to " + endpoint() + ": " + link_.error());
    driver_.drain_cues(nullptr, driver_.now());
    const bool reset = driver_.reset_.exchange(false);
    const bool due =
        reset || !attempted_ || (driver_.auto_reconnect_.load() && driver_.now() >= retry_at_);
    if (estop_ || !due) {
        if (estop_ && state != LinkState::EmergencyStop)
            state = go(LinkState::EmergencyStop, "emergency stop");
        else if (!estop_ && state == LinkState::EmergencyStop)
            state = go(LinkState::Disconnected, "emergency stop released");
        driver_.wait(std::chrono::milliseconds(5));
        return state;
    }
    return go(LinkState::Connecting, "connecting to " + endpoint());
}

LinkState NetworkedArm::connecting() {
    attempted_ = true;
    try {
        link_.open();
        const LinkState next =
            restart("running on " + endpoint() + " at " +
                        std::to_string(static_cast<int>(std::lround(1.0 / link_.period()))) + " Hz",
                    true);
        backoff_.reset();
        last_state_ = driver_.now();
        driver_.publish_joints(link_.sample().q);
        return next;
    } catch (const std::exception& e) {
        link_.close(false);
        return lose("cannot drive the arm at " + endpoint() + ": " + e.what());
    }
}

std::optional<LinkState> NetworkedArm::taken_over() {
    if (!link_.connected())
        return unconnected();
    if (!poll())
        return stalled();
    if (estop_)
        return stop_now();
    if (link_.sample().safety == rtde::SafetyMode::ProtectiveStop)
        return protective_stopped();
    return std::nullopt;
}

LinkState NetworkedArm::running() {
    if (const std::optional<LinkState> next = taken_over())
        return *next;
    const ControllerSample& sample = link_.sample();
    if (!sample.program_running || !controller_) {
        driver_.drain_cues(nullptr, t_);
        if (reset_)
            return restart_program();
        controller_.reset();
        return go(LinkState::Fault,
                  "the control program stopped on the controller; reset to restart it");
    }
    if (!plan_cycle(controller_.get()))
        return LinkState::Running; // handled as a lost connection next time round
    const robot::SafetyFault fault = controller_->limiter().fault();
    if (fault != robot::SafetyFault::None) {
        driver_.fault_.store(static_cast<int>(fault));
        return go(LinkState::Fault,
                  std::string("the arm stopped: ") + std::string(describe(fault)));
    }
    driver_.cycles_.fetch_add(1, std::memory_order_relaxed);
    return LinkState::Running;
}

LinkState NetworkedArm::fault() {
    if (const std::optional<LinkState> next = taken_over())
        return *next;
    const ControllerSample& sample = link_.sample();
    if (!sample.program_running || !controller_) {
        // The program stopped (now or before): a reset starts it again.
        driver_.drain_cues(nullptr, t_);
        return reset_ ? restart_program() : LinkState::Fault;
    }
    // The limiter's fault: the plan goes on, holding the arm, taking no cues, until a reset.
    if (!plan_cycle(nullptr) || !reset_)
        return LinkState::Fault;
    controller_ = std::make_unique<robot::RobotController>(
        driver_.model_, driver_.keyboard_, driver_.networked_settings(link_.period()), sample.q);
    driver_.fault_.store(0);
    go(LinkState::Running, "running again");
    driver_.cycles_.fetch_add(1, std::memory_order_relaxed);
    return LinkState::Running;
}

LinkState NetworkedArm::protective_stop() {
    if (const std::optional<LinkState> next = taken_over())
        return *next;
    // Normal again (unlocked): the program restarts (no plan runs in a protective stop).
    driver_.drain_cues(nullptr, t_);
    return restart_program();
}

LinkState NetworkedArm::emergency_stop() {
    if (!link_.connected())
        return unconnected();
    if (!poll())
        return stalled();
    if (estop_) {
        driver_.drain_cues(nullptr, t_);
        return LinkState::EmergencyStop;
    }
    if (link_.sample().safety == rtde::SafetyMode::ProtectiveStop)
        return protective_stopped();
    // Released: the program (that stopj ended) restarts on the same connection.
    driver_.drain_cues(nullptr, t_);
    return restart_program();
}

bool NetworkedArm::poll() {
    if (!link_.poll())
        return false;
    // A reset is taken only where it can act: unconnected, or with a fresh state.
    reset_ = driver_.reset_.exchange(false);
    last_state_ = driver_.now();
    t_ = time_base_ + link_.sample().timestamp;
    driver_.publish_joints(link_.sample().q);
    return true;
}

LinkState NetworkedArm::stalled() {
    if (driver_.now() - last_state_ > driver_.settings_.stall_timeout) {
        link_.close(false);
        return lose("the controller at " + endpoint() + " sent no state for " +
                    std::to_string(driver_.settings_.stall_timeout) + " s");
    }
    driver_.wait(std::chrono::microseconds(200));
    return state_;
}

LinkState NetworkedArm::stop_now() {
    link_.send(rtde::ControlCommand::Stop, link_.sample().q);
    controller_.reset();
    go(LinkState::EmergencyStop, "emergency stop: stopj sent");
    driver_.drain_cues(nullptr, t_);
    return LinkState::EmergencyStop;
}

LinkState NetworkedArm::protective_stopped() {
    LinkState state = state_;
    if (state != LinkState::ProtectiveStop) {
        controller_.reset();
        driver_.fault_.store(0);
        state =
            go(LinkState::ProtectiveStop, "the controller made a protective stop; reset to go on");
    }
    driver_.drain_cues(nullptr, t_);
    if (reset_) {
        // The dashboard's unlock, as on a real controller; the program restarts once the
        // controller reports normal again.
        try {
            rtde::unlock_protective_stop(link_settings_.address.host,
                                         link_settings_.address.dashboard_port,
                                         driver_.settings_.link.timeout);
            state =
                go(LinkState::ProtectiveStop, "protective stop unlocked; restarting the program");
        } catch (const std::exception& e) {
            state =
                go(LinkState::ProtectiveStop, std::string("cannot unlock the protective stop: ") +
                                                  e.what() + " (unlock it on the teach pendant)");
        }
    }
    return state;
}

LinkState NetworkedArm::restart_program() {
    try {
        return restart("running again", false);
    } catch (const std::exception& e) {
        link_.close(false);
        return lose(std::string("cannot restart the control program: ") + e.what());
    }
}

bool NetworkedArm::plan_cycle(robot::RobotController* cued) {
    driver_.drain_cues(cued, t_);
    // One plan cycle per controller cycle, also for states the control thread was too late to
    // see (their targets were never sent; the plan stays the one simulation would run).
    const double period = link_.period();
    const double timestamp = link_.sample().timestamp;
    const double behind = std::round((timestamp - planned_until_) / period);
    const int cycles = std::clamp(static_cast<int>(behind), 1, kMaxCatchUpCycles);
    for (int c = cycles - 1; c > 0; --c)
        controller_->cycle(t_ - c * period);
    planned_until_ = timestamp;
    const robot::Joints& target = controller_->cycle(t_);
    if (!link_.send(rtde::ControlCommand::Servo, target))
        return false;
    driver_.targets_sent_.fetch_add(1, std::memory_order_relaxed);
    return true;
}

// Starts the control program and publishes Running; a new connection is counted before, so that
// whoever sees Running also sees it counted.
LinkState NetworkedArm::restart(const std::string& why, bool new_connection) {
    link_.start_program();
    time_base_ = driver_.now() - link_.sample().timestamp;
    planned_until_ = link_.sample().timestamp;
    driver_.controller_offset_.store(time_base_, std::memory_order_relaxed);
    controller_ = std::make_unique<robot::RobotController>(
        driver_.model_, driver_.keyboard_, driver_.networked_settings(link_.period()),
        link_.sample().q);
    driver_.required_lead_.store(controller_->required_lead());
    driver_.period_.store(link_.period());
    driver_.fault_.store(0);
    if (new_connection)
        driver_.connections_.fetch_add(1);
    return go(LinkState::Running, why);
}

LinkState NetworkedArm::lose(const std::string& why) {
    controller_.reset();
    driver_.failed_connections_.fetch_add(1);
    retry_at_ = driver_.now() + backoff_.next_delay();
    return go(driver_.auto_reconnect_.load() ? LinkState::Reconnecting : LinkState::Disconnected,
              why);
}

LinkState NetworkedArm::go(LinkState next, std::string_view why) {
    driver_.set_state(next, why);
    return next;
}

std::string NetworkedArm::endpoint() const {
    return link_settings_.address.host + ":" + std::to_string(link_settings_.address.rtde_port);
}

} // namespace duet::arm
