#include "arm/arm_driver.hpp"

#include "arm/networked_arm.hpp"
#include "arm/reconnect_backoff.hpp"
#include "robot/kinematics.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <exception>
#include <memory>
#include <stdexcept>
#include <thread>

namespace duet::arm {
namespace {

using Clock = std::chrono::steady_clock;

/// s: times on the host's clock closer than this are the same time (a cycle on a period's
/// boundary, computed from another origin, differs from it only in the last bits).
constexpr double kStepTolerance = 1e-9;
/// rad: the simulated joints this close to their target (and no stroke planned) are at rest.
constexpr double kRestTolerance = 1e-6;

bool usable_rate(double rate) noexcept {
    return rate == 125.0 || rate == 500.0;
}

} // namespace

bool AddressRequest::from(const ControllerAddress& address, AddressRequest& out) noexcept {
    if (address.host.empty() || address.host.size() >= out.host.size())
        return false;
    out.host.fill('\0');
    std::memcpy(out.host.data(), address.host.data(), address.host.size());
    out.rtde_port = address.rtde_port;
    out.script_port = address.script_port;
    out.dashboard_port = address.dashboard_port;
    return true;
}

ControllerAddress AddressRequest::address() const {
    ControllerAddress a;
    a.host = std::string(host.data(), ::strnlen(host.data(), host.size()));
    a.rtde_port = rtde_port;
    a.script_port = script_port;
    a.dashboard_port = dashboard_port;
    return a;
}

ArmDriver::ArmDriver(const robot::RobotModel& model, const robot::Keyboard& keyboard,
                     ArmDriverSettings settings)
    : model_(model), keyboard_(keyboard), settings_(std::move(settings)), epoch_(Clock::now()),
      cues_(settings_.cue_capacity), keys_(settings_.key_capacity), addresses_(8),
      auto_reconnect_(settings_.auto_reconnect), requested_mode_(static_cast<int>(settings_.mode)),
      requested_rate_(settings_.rate), requested_lookahead_(settings_.link.lookahead_time),
      requested_gain_(settings_.link.gain), mode_(static_cast<int>(settings_.mode)),
      address_(settings_.link.address) {
    if (!usable_rate(settings_.rate))
        throw std::invalid_argument("the arm's control rate must be 125 Hz or 500 Hz");
    if (const auto problem = RtdeLink(settings_.link).script().problem())
        throw std::invalid_argument(*problem);
    ReconnectBackoff(settings_.backoff_initial, settings_.backoff_maximum); // checks them
    if (!(settings_.stall_timeout > 0.0))
        throw std::invalid_argument("the stall timeout must be positive");
    measure_stroke_leads();
    sem_init(&step_asked_, 0, 0);
    sem_init(&step_done_, 0, 0);
}

void ArmDriver::measure_stroke_leads() {
    // Both rates' stroke leads up front: measuring takes a simulated stroke, not for a switch.
    std::map<double, double> leads;
    for (const double rate : {125.0, 500.0}) {
        robot::ControllerSettings c = settings_.control;
        c.period = 1.0 / rate;
        c.stroke_lead.reset();
        c.servo.lookahead_time = settings_.link.lookahead_time;
        c.servo.gain = settings_.link.gain;
        leads[c.period] = robot::RobotController::measure_stroke_lead(model_, keyboard_, c);
    }
    stroke_leads_ = std::move(leads);
}

void ArmDriver::request_servo(double lookahead_time, double gain) noexcept {
    requested_lookahead_.store(lookahead_time);
    requested_gain_.store(gain);
}

bool ArmDriver::servo_changed() const noexcept {
    return requested_lookahead_.load() != settings_.link.lookahead_time ||
           requested_gain_.load() != settings_.link.gain;
}

void ArmDriver::apply_servo_request() {
    if (!servo_changed())
        return;
    RtdeLinkSettings wanted = settings_.link;
    wanted.lookahead_time = requested_lookahead_.load();
    wanted.gain = requested_gain_.load();
    const RtdeLinkSettings kept = settings_.link;
    settings_.link = wanted;
    try {
        if (const auto problem = RtdeLink(wanted).script().problem())
            throw std::invalid_argument(*problem);
        measure_stroke_leads();
    } catch (...) {
        // Unusable: keep driving with the servo settings that work, and say why (the caller).
        settings_.link = kept;
        requested_lookahead_.store(kept.lookahead_time);
        requested_gain_.store(kept.gain);
        throw;
    }
}

ArmDriver::~ArmDriver() {
    stop();
    sem_destroy(&step_asked_);
    sem_destroy(&step_done_);
}

void ArmDriver::start() {
    if (!thread_.joinable())
        thread_ = std::thread([this] { control_loop(); });
}

void ArmDriver::stop() noexcept {
    quit_.store(true);
    if (thread_.joinable())
        thread_.join();
}

void ArmDriver::on_change(std::function<void(LinkState, std::string_view)> callback) {
    const std::lock_guard lock(mutex_);
    on_change_ = std::move(callback);
}

double ArmDriver::now() const noexcept {
    if (stepping_.load())
        return stepped_now_.load();
    return std::chrono::duration<double>(Clock::now() - epoch_).count() + steady_offset_.load();
}

namespace {

Clock::time_point deadline_in(double seconds) {
    return Clock::now() +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

/// Waits for `semaphore` until `deadline` (steady clock); false when it ran out.
bool wait_until(sem_t& semaphore, Clock::time_point deadline) noexcept {
    for (;;) {
        const auto left = deadline - Clock::now();
        if (left <= Clock::duration::zero())
            return sem_trywait(&semaphore) == 0;
        timespec until{};
        clock_gettime(CLOCK_REALTIME, &until);
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
        until.tv_sec += static_cast<time_t>(ns / 1'000'000'000);
        until.tv_nsec += static_cast<long>(ns % 1'000'000'000);
        if (until.tv_nsec >= 1'000'000'000) {
            until.tv_nsec -= 1'000'000'000;
            ++until.tv_sec;
        }
        if (sem_timedwait(&semaphore, &until) == 0)
            return true;
        if (errno != EINTR && errno != ETIMEDOUT)
            return false;
    }
}

} // namespace

bool ArmDriver::await_free_wheel(double timeout) noexcept {
    const auto deadline = deadline_in(timeout);
    // A host that free-wheels may block: it waits for the control thread, at most `timeout`.
    while (!free_wheeling_.load()) {
        if (!free_wheel_requested_.load() || quit_.load() || Clock::now() > deadline)
            return false;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return true;
}

void ArmDriver::note_target(double t) noexcept {
    overdue_before_.store(latest_target_.load(std::memory_order_relaxed),
                          std::memory_order_relaxed);
    latest_target_.store(t, std::memory_order_relaxed);
}

void ArmDriver::post_advance(double t) noexcept {
    note_target(t);
    step_target_.store(t);
    steps_asked_.fetch_add(1);
    // Wakes the control thread without waiting for it (sem_post neither blocks nor allocates;
    // jalv wakes its worker from the audio thread the same way). Not stepping yet, the thread
    // sees the step within its 10 ms round.
    if (stepping_.load())
        sem_post(&step_asked_);
}

bool ArmDriver::advance_to(double t, double timeout) noexcept {
    const auto deadline = deadline_in(timeout);
    if (!free_wheeling_.load())
        return false;
    note_target(t);
    step_target_.store(t);
    const std::uint64_t asked = steps_asked_.fetch_add(1) + 1;
    sem_post(&step_asked_);
    // Sleeps until the control thread says the step is done (a done of an earlier step that
    // ran out is passed over by its number).
    while (steps_done_.load() < asked) {
        if (!free_wheeling_.load() || !wait_until(step_done_, deadline))
            return steps_done_.load() >= asked;
    }
    return true;
}

ArmMode ArmDriver::effective_mode() const noexcept {
    return free_wheel_requested_.load() ? ArmMode::Simulation
                                        : static_cast<ArmMode>(requested_mode_.load());
}

bool ArmDriver::stepped_requested() const noexcept {
    return free_wheel_requested_.load() ||
           (host_clock_requested_.load() && effective_mode() == ArmMode::Simulation);
}

bool ArmDriver::post_cue(const robot::Cue& cue, double arrival) noexcept {
    if (cues_.try_push({cue, arrival}))
        return true;
    cues_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
}

bool ArmDriver::post_retime(double intended, double sound_time, double arrival) noexcept {
    if (cues_.try_push({robot::Cue{music::Chord::C, sound_time}, arrival, intended}))
        return true;
    retimes_unknown_.fetch_add(1, std::memory_order_relaxed);
    return false;
}

void ArmDriver::request_rate(double rate) noexcept {
    if (usable_rate(rate))
        requested_rate_.store(rate);
}

ArmStatus ArmDriver::status() const noexcept {
    ArmStatus s;
    s.mode = static_cast<ArmMode>(mode_.load());
    s.state = static_cast<LinkState>(state_.load());
    s.fault = static_cast<robot::SafetyFault>(fault_.load());
    for (std::size_t j = 0; j < 6; ++j)
        s.q[j] = q_[j].load(std::memory_order_relaxed);
    s.required_lead = required_lead_.load();
    s.period = period_.load();
    s.controller_offset = controller_offset_.load();
    s.connections = connections_.load();
    s.failed_connections = failed_connections_.load();
    s.cues = cues_taken_.load();
    s.cues_dropped = cues_dropped_.load();
    s.cycles = cycles_.load();
    s.targets_sent = targets_sent_.load();
    s.keys_dropped = keys_dropped_.load();
    s.keys_late = keys_late_.load();
    s.retimes = retimes_.load();
    s.retimes_refused = retimes_refused_.load();
    s.retimes_unknown = retimes_unknown_.load();
    return s;
}

std::string ArmDriver::message() const {
    const std::lock_guard lock(mutex_);
    return message_;
}

ControllerAddress ArmDriver::address() const {
    const std::lock_guard lock(mutex_);
    return address_;
}

void ArmDriver::set_state(LinkState state, std::string_view why) {
    const bool changed = state_.exchange(static_cast<int>(state)) != static_cast<int>(state);
    std::function<void(LinkState, std::string_view)> callback;
    {
        const std::lock_guard lock(mutex_);
        if (!changed && message_ == why)
            return;
        message_ = std::string(why);
        callback = on_change_;
    }
    if (callback)
        callback(state, why);
}

void ArmDriver::publish_joints(const robot::Joints& q) noexcept {
    for (int j = 0; j < 6; ++j)
        q_[static_cast<std::size_t>(j)].store(q[j], std::memory_order_relaxed);
}

bool ArmDriver::take_address_requests() {
    bool changed = false;
    while (const auto request = addresses_.try_pop()) {
        const ControllerAddress a = request->address();
        const std::lock_guard lock(mutex_);
        changed = changed || !(a == address_);
        address_ = a;
    }
    return changed;
}

bool ArmDriver::mode_changed(ArmMode mode, double rate) noexcept {
    if (quit_.load() || effective_mode() != mode || servo_changed() ||
        free_wheel_requested_.load() != free_wheeling_.load() ||
        stepped_requested() != stepping_.load())
        return true;
    return mode != ArmMode::Robot && requested_rate_.load() != rate;
}

robot::ControllerSettings ArmDriver::control_settings(double period) const {
    robot::ControllerSettings c = settings_.control;
    c.period = period;
    c.servo.lookahead_time = settings_.link.lookahead_time;
    c.servo.gain = settings_.link.gain;
    const auto lead = stroke_leads_.find(period);
    if (lead != stroke_leads_.end())
        c.stroke_lead = lead->second;
    return c;
}

robot::ControllerSettings ArmDriver::networked_settings(double period) const {
    // A target computed from cycle k's state reaches the program in cycle k + 1: one period
    // more between a stroke's start and its sound than in simulation.
    robot::ControllerSettings c = control_settings(period);
    if (c.stroke_lead)
        *c.stroke_lead += period;
    return c;
}

void ArmDriver::take_cue(robot::RobotController* controller, const PostedCue& cue,
                         double t) noexcept {
    if (std::isfinite(cue.retimes)) {
        const robot::RetimeResult r = controller != nullptr
                                          ? controller->retime(cue.retimes, cue.cue.sound_time, t)
                                          : robot::RetimeResult::unknown;
        const bool moved =
            r == robot::RetimeResult::moved || r == robot::RetimeResult::moved_partly;
        (moved                                ? retimes_
         : r == robot::RetimeResult::too_late ? retimes_refused_
                                              : retimes_unknown_)
            .fetch_add(1, std::memory_order_relaxed);
        return;
    }
    if (controller != nullptr && controller->cue(cue.cue, t))
        cues_taken_.fetch_add(1, std::memory_order_relaxed);
    else
        cues_dropped_.fetch_add(1, std::memory_order_relaxed);
}

const PostedCue* ArmDriver::next_cue() noexcept {
    if (!held_cue_)
        held_cue_ = cues_.try_pop();
    return held_cue_ ? &*held_cue_ : nullptr;
}

void ArmDriver::drain_cues(robot::RobotController* controller, double t) noexcept {
    while (const PostedCue* cue = next_cue()) {
        take_cue(controller, *cue, t);
        held_cue_.reset();
    }
}

void ArmDriver::drain_arrived_cues(robot::RobotController* controller, double t) noexcept {
    // The cues come in the order they arrived; a cue stamped −∞ (posted on the steady clock) is
    // taken at once.
    while (const PostedCue* cue = next_cue()) {
        if (!(cue->arrival <= t + kStepTolerance))
            return;
        take_cue(controller, *cue, t);
        held_cue_.reset();
    }
}

void ArmDriver::push_key(const robot::KeyEvent& event) noexcept {
    if (!keys_.try_push(event))
        keys_dropped_.fetch_add(1, std::memory_order_relaxed);
}

void ArmDriver::wait(std::chrono::microseconds time) const noexcept {
    std::this_thread::sleep_for(time);
}

void ArmDriver::control_loop() {
    while (!quit_.load()) {
        const bool blocking = free_wheel_requested_.load();
        const bool stepped = stepped_requested();
        const ArmMode mode = effective_mode();
        const double rate = requested_rate_.load();
        mode_.store(static_cast<int>(mode));
        fault_.store(0);
        set_state(LinkState::Starting, std::string("starting the ") + std::string(name(mode)));
        try {
            try {
                apply_servo_request();
            } catch (const std::exception& e) {
                set_state(LinkState::Starting,
                          std::string("servo settings refused, keeping the last: ") + e.what());
            }
            if (mode == ArmMode::Simulation)
                run_simulation(rate, stepped, blocking);
            else
                run_networked(mode, rate);
        } catch (const std::exception& e) {
            set_state(LinkState::Fault, e.what());
            // Nothing moves; wait for another mode, a reset or the end.
            while (!mode_changed(mode, rate) && !reset_.exchange(false)) {
                drain_cues(nullptr, now());
                wait(std::chrono::milliseconds(10));
            }
        }
    }
    set_state(LinkState::Starting, "stopped");
}

void ArmDriver::run_simulation(double rate, bool stepped, bool blocking) {
    const double period = 1.0 / rate;
    const robot::ControllerSettings control = control_settings(period);
    robot::Kinematics kinematics(model_);
    const robot::Joints start =
        robot::chord_hover_pose(kinematics, keyboard_, music::Chord::C, control.stroke.hover);
    robot::ServoSettings servo = control.servo;
    servo.period = period;
    robot::SimulatedArm arm(model_, keyboard_, start, servo);
    auto controller = std::make_unique<robot::RobotController>(model_, keyboard_, control, start);
    required_lead_.store(controller->required_lead());
    period_.store(period);
    publish_joints(arm.joints());

    LinkState state = LinkState::Running;
    set_state(state, "simulating the arm at " + std::to_string(static_cast<int>(rate)) + " Hz" +
                         (blocking  ? ", free-wheeling"
                          : stepped ? ", on the host's clock"
                                    : ""));
    robot::Joints target = start; // the last servo target
    // One control cycle at time t.
    const auto cycle = [&](double t) {
        const bool estop = estop_.load();
        const bool reset = reset_.exchange(false);
        if (estop && state != LinkState::EmergencyStop) {
            controller->trip(robot::SafetyFault::Requested);
            state = LinkState::EmergencyStop;
            set_state(state, "emergency stop: the arm stops");
        } else if ((!estop && state == LinkState::EmergencyStop) ||
                   (reset && state == LinkState::Fault)) {
            controller =
                std::make_unique<robot::RobotController>(model_, keyboard_, control, arm.joints());
            fault_.store(0);
            state = LinkState::Running;
            set_state(state, "running again");
        }
        robot::RobotController* taking = state == LinkState::Running ? controller.get() : nullptr;
        if (stepped)
            drain_arrived_cues(taking, t);
        else
            drain_cues(taking, t);
        target = controller->cycle(t);
        const double arm_time = arm.time();
        for (robot::KeyEvent e : arm.servo(target)) {
            e.time = t + (e.time - arm_time);
            push_key(e);
        }
        publish_joints(arm.joints());
        const robot::SafetyFault fault = controller->limiter().fault();
        if (state == LinkState::Running && fault != robot::SafetyFault::None) {
            fault_.store(static_cast<int>(fault));
            state = LinkState::Fault;
            set_state(state, std::string("the arm stopped: ") + std::string(describe(fault)));
        }
        if (state == LinkState::Running)
            cycles_.fetch_add(1, std::memory_order_relaxed);
    };

    if (stepped) {
        // The host's clock: cycles at origin + k period, each run once the host has posted a
        // target beyond it (a cycle on a target runs with the next step, after the cues of the
        // period that begins there). While the arm is at rest the grid is re-anchored on the
        // next cue's arrival, so that its phase comes from the cues, not from when the clock
        // started (live, the plugin runs periods before the take; offline, from frame 0):
        // hovering, the arm holds one pose, and where in time its cycles sample that pose moves
        // nothing.
        const auto at_rest = [&] {
            if (state != LinkState::Running || controller->planner().planned() > 0)
                return false;
            return (arm.joints() - target).cwiseAbs().maxCoeff() < kRestTolerance;
        };
        const double t0 = now();
        stepped_now_.store(t0);
        steps_done_.store(steps_asked_.load());
        free_wheeling_.store(blocking);
        stepping_.store(true);
        double origin = t0;
        std::int64_t next = 1; // the next cycle: origin + next period
        while (!mode_changed(ArmMode::Simulation, rate)) {
            take_address_requests();
            if (steps_done_.load() == steps_asked_.load()) {
                // Woken by the host's next step, or every 10 ms to see a change of mode.
                wait_until(step_asked_, deadline_in(0.01));
                continue;
            }
            const std::uint64_t asked = steps_asked_.load();
            const double until = step_target_.load();
            for (;;) {
                double t = origin + static_cast<double>(next) * period;
                if (at_rest()) {
                    const PostedCue* cue = next_cue();
                    if (cue != nullptr && std::isfinite(cue->arrival) &&
                        cue->arrival <= t + kStepTolerance) {
                        origin = cue->arrival;
                        next = 0;
                        t = origin;
                    }
                }
                if (!(t < until - kStepTolerance))
                    break;
                ++next;
                cycle(t);
            }
            stepped_now_.store(std::max(stepped_now_.load(), until));
            steps_done_.store(asked);
            if (blocking)
                sem_post(&step_done_);
        }
        // Back on the steady clock, from where the stepped one had got to.
        steady_offset_.store(stepped_now_.load() -
                             std::chrono::duration<double>(Clock::now() - epoch_).count());
        free_wheeling_.store(false);
        stepping_.store(false);
        return;
    }
    const auto step =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    auto next = Clock::now();
    while (!mode_changed(ArmMode::Simulation, rate)) {
        take_address_requests();
        next += step;
        std::this_thread::sleep_until(next);
        if (next + std::chrono::seconds(1) < Clock::now())
            next = Clock::now(); // a long stop (a debugger): no catching up
        cycle(std::chrono::duration<double>(next - epoch_).count() + steady_offset_.load());
    }
}

void ArmDriver::run_networked(ArmMode mode, double rate) {
    NetworkedArm arm(*this, mode, rate);
    while (!mode_changed(mode, rate) && arm.step()) {
    }
}

} // namespace duet::arm
