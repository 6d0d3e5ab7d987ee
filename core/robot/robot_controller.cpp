#include "robot/robot_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace duet::robot {

int default_horizon(double period) noexcept {
    constexpr double preview = 0.04; // s
    if (!(period > 0.0) || !std::isfinite(period))
        return 10;
    return std::max(10, static_cast<int>(std::ceil(preview / period - 1e-9)));
}

namespace {

ControllerSettings resolved(ControllerSettings s) {
    if (s.horizon <= 0)
        s.horizon = default_horizon(s.period);
    return s;
}

SafetyLimits limits_for(const RobotModel& model, const Keyboard& keyboard,
                        const ControllerSettings& s) {
    return s.limits ? *s.limits : rehearsal_limits(model, keyboard, s.period);
}

MpcSettings mpc_for(const SafetyLimits& limits, const ControllerSettings& s) {
    MpcSettings m = mpc_settings(limits, s.horizon);
    m.tracking_weight = s.tracking_weight;
    m.effort_weight = s.effort_weight;
    m.acceleration_weight = s.acceleration_weight;
    m.solver = s.mpc_solver;
    return m;
}

Kinematics::IkOptions ik_for(const ControllerSettings& s) {
    Kinematics::IkOptions o;
    o.newton_iterations = s.ik_newton_iterations;
    return o;
}

PlannerTiming timing_for(const RobotModel& model, const Keyboard& keyboard,
                         const ControllerSettings& s) {
    PlannerTiming t;
    t.switching = s.switching;
    t.stroke_lead =
        s.stroke_lead ? *s.stroke_lead : RobotController::measure_stroke_lead(model, keyboard, s);
    return t;
}

} // namespace

Joints chord_hover_pose(Kinematics& kinematics, const Keyboard& keyboard, music::Chord chord,
                        double hover) {
    const IkResult ik = kinematics.inverse(keyboard.chord_hand_pose(chord, hover),
                                           keyboard.calibration().reference_pose);
    if (!ik.ok())
        throw std::runtime_error("robot: no joint solution hovers over " +
                                 std::string(music::name(chord)));
    return ik.q;
}

RobotController::RobotController(const RobotModel& model, const Keyboard& keyboard,
                                 const ControllerSettings& settings, const Joints& start,
                                 music::Chord start_chord)
    : settings_(resolved(settings)), profile_(settings_.oscillator),
      kinematics_(model, ik_for(settings_)),
      planner_(keyboard, profile_, settings_.stroke, timing_for(model, keyboard, settings_),
               start_chord),
      mpc_(model, mpc_for(limits_for(model, keyboard, settings_), settings_)),
      limiter_(model, limits_for(model, keyboard, settings_), start),
      references_(static_cast<std::size_t>(settings_.horizon)) {
    settings_.stroke_lead = planner_.timing().stroke_lead;
}

bool RobotController::cue(const Cue& cue, double now) noexcept {
    return planner_.cue(cue, now);
}

RetimeResult RobotController::retime(double intended, double sound_time, double now) noexcept {
    return planner_.retime(intended, sound_time, now + (settings_.horizon + 1) * settings_.period);
}

const Joints& RobotController::cycle(double now) noexcept {
    report_ = CycleReport{};
    planner_.forget_before(now);
    if (limiter_.fault() != SafetyFault::None)
        return limiter_.no_command();
    const double period = settings_.period;
    for (std::size_t k = 0; k < references_.size(); ++k)
        references_[k] = planner_.reference(now + period * static_cast<double>(k + 1));
    const Joints& q = limiter_.position();
    const IkResult ik = kinematics_.inverse(references_.front(), q);
    report_.ik = ik.status;
    if (!ik.ok()) {
        limiter_.trip(SafetyFault::IkFailure);
        return limiter_.no_command();
    }
    const MpcResult& step = mpc_.solve(q, limiter_.velocity(), references_);
    report_.mpc_ok = step.ok;
    report_.workspace_rows = step.workspace_rows;
    report_.first_step_scale = step.first_step_scale;
    if (!step.ok) {
        limiter_.trip(SafetyFault::MotionPlanFailure);
        return limiter_.no_command();
    }
    return limiter_.command(step.next);
}

double RobotController::measure_stroke_lead(const RobotModel& model, const Keyboard& keyboard,
                                            ControllerSettings settings) {
    settings.stroke_lead = 0.0;
    Kinematics kinematics(model);
    const Joints start = chord_hover_pose(
        kinematics, keyboard, keyboard.calibration().reference_chord, settings.stroke.hover);
    RobotController controller(model, keyboard, settings, start,
                               keyboard.calibration().reference_chord);
    ServoSettings servo = settings.servo;
    servo.period = settings.period;
    SimulatedArm arm(model, keyboard, start, servo);
    constexpr double kStart = 0.1;
    controller.cue({keyboard.calibration().reference_chord, kStart}, 0.0);
    const double end = kStart + controller.profile_.duration() + 0.5;
    for (long k = 0; static_cast<double>(k) * settings.period < end; ++k) {
        const double now = static_cast<double>(k) * settings.period;
        for (const KeyEvent& e : arm.servo(controller.cycle(now)))
            if (e.on)
                return e.time - kStart;
    }
    throw std::runtime_error("robot: the stroke sounds no note through servoj (lookahead " +
                             std::to_string(servo.lookahead_time) + " s, gain " +
                             std::to_string(servo.gain) +
                             "): shorten the lookahead time or "
                             "deepen the stroke");
}

} // namespace duet::robot
