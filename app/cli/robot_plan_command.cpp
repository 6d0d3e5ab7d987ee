// duet-cli robot-plan: the robot's motion for a rendered take, on the simulated arm: joint
// trajectories (CSV), key contact against the intended times, and (built with the GUI) PNG plots.
#include "args.hpp"
#include "command.hpp"
#include "paths/paths.hpp"
#include "plot_files.hpp"
#include "robot/keyboard.hpp"
#include "robot/keyboard_file.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "robot/take_cues.hpp"
#include "robot/take_simulation.hpp"

#ifdef DUET_HAVE_PLOTS
#include "plots/robot_plots.hpp"

#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace duet::cli {

namespace {

constexpr const char* kUsage = R"(usage: duet-cli robot-plan TAKE.json [options]

Plans the robot's motion for a take (the take.json of `duet-cli render` or of a rehearsal): every
stroke the take's partner sounded (its "strokes": the arm's keys, or the chords without an arm) is
a chord the robot must sound at that time, its cue reaching the robot the accompanist's lead
earlier (its "accompanist_controls"), and the robot's own control loop (planner, inverse
kinematics, supervisory MPC, safety limiter) drives a simulated UR5 whose fingertips press a
simulated keyboard. A stroke whose keys make none of the seven triads of C is left out (the arm
plays none). Writes into DIR:
  joints.csv          per servo period: the commanded and the simulated joints (rad), the
                      reference along the keyboard and above the keys, the simulated hand (m)
  keys.csv            per stroke: chord, intended time, key contact per finger, error
  robot_plan.json     the summary: leads, key-contact error (mean and max), faults, limits
  joint_angles.png    the six joint angles over time (built with Qt 6 Charts)
  keyboard_path.png   the hand's path along the keyboard with the chord nodes
and prints the summary. A take rendered with the arm in the chain (render's default) was cued with
the lead the arm asked for; one rendered with --no-arm has lead 0, and every stroke is late.

options:
  -o, --output DIR        output folder (default: TAKE without .json, plus "-robot")
  --rate HZ               servo rate: 125 (CB3, default) or 500 (e-Series)
  --lookahead S           servoj lookahead time of the simulated arm, 0.03..0.2 (default 0.03)
  --gain G                servoj gain, 100..2000 (default 300)
  --horizon N             MPC horizon in servo periods, 1..50 (default: at least 10 and 40 ms,
                          10 at 125 Hz, 20 at 500 Hz)
  --keyboard FILE         keyboard calibration (duet-keyboard JSON; default: the built-in one,
                          reference pose 0, -1.9, 1.9, -1.57, -1.5708, 0 rad)
  --urdf FILE             the arm (default: the bundled UR5)
  --plot-width PX         width of each PNG (200..8000, default 900)
  --plot-height PX        height of each PNG (150..8000, default 500)
  --no-plots              write no PNG
)";

using json = nlohmann::ordered_json;

json optional_number(const std::optional<double>& v) {
    return v ? json(*v) : json(nullptr);
}

void write_joints_csv(const std::filesystem::path& path, const robot::TakeSimulation& sim) {
    std::ofstream out(path);
    out << "time,cmd_q1,cmd_q2,cmd_q3,cmd_q4,cmd_q5,cmd_q6,arm_q1,arm_q2,arm_q3,arm_q4,arm_q5,"
           "arm_q6,ref_along,ref_lift,hand_x,hand_z\n";
    char line[512];
    for (const robot::TakeSample& s : sim.samples) {
        int n = std::snprintf(line, sizeof line, "%.4f", s.time);
        for (int j = 0; j < robot::kJointCount; ++j)
            n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.6f",
                               s.command(j));
        for (int j = 0; j < robot::kJointCount; ++j)
            n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.6f",
                               s.arm(j));
        std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.6f,%.6f,%.6f,%.6f\n",
                      s.along, s.lift, s.hand_x, s.hand_z);
        out << line;
    }
    if (!out)
        throw std::runtime_error(path.string() + ": could not write");
}

void write_keys_csv(const std::filesystem::path& path, const robot::TakeSimulation& sim) {
    std::ofstream out(path);
    out << "stroke,chord,intended,planned_start,late,note_little,on_little,note_middle,on_middle,"
           "note_thumb,on_thumb,contact,error_ms\n";
    char line[512];
    for (std::size_t i = 0; i < sim.strokes.size(); ++i) {
        const robot::StrokeOutcome& o = sim.strokes[i];
        int n = std::snprintf(line, sizeof line, "%zu,%s,%.4f,%.4f,%d", i + 1,
                              std::string(music::name(o.plan.chord)).c_str(), o.plan.intended,
                              o.plan.start, o.plan.late ? 1 : 0);
        for (std::size_t f = 0; f < 3; ++f) {
            n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%d,",
                               o.notes[f]);
            if (o.sounded[f])
                n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%.5f",
                                   *o.sounded[f]);
        }
        if (o.contact)
            std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.5f,%.3f\n",
                          *o.contact, *o.error * 1000.0);
        else
            std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",,\n");
        out << line;
    }
    if (!out)
        throw std::runtime_error(path.string() + ": could not write");
}

/// Fig. 15b (the joint angles) and Fig. 10 (the hand's path along the keyboard).
PlotFiles motion_plots(const Args& args, const std::filesystem::path& dir,
                       const robot::TakeSimulation& sim, double white_key_width) {
#ifdef DUET_HAVE_PLOTS
    return write_plots(args, dir, [&](QSize size) {
        return NamedImages{{"joint_angles", ui::draw_joint_angles(sim, size)},
                           {"keyboard_path", ui::draw_keyboard_path(sim, white_key_width, size)}};
    });
#else
    (void)sim;
    (void)white_key_width;
    return write_plots(args, dir);
#endif
}

int robot_plan(std::span<char* const> argv) {
    const Args args(argv,
                    {"-o", "--output", "--rate", "--lookahead", "--gain", "--horizon", "--keyboard",
                     "--urdf", "--plot-width", "--plot-height"},
                    {"--no-plots", "--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (args.positional().size() != 1)
        throw UsageError("robot-plan takes one take file (take.json of duet-cli render)\n\n" +
                         std::string(kUsage));
    const std::filesystem::path take_path = args.positional().front();
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    std::filesystem::path dir = output ? std::filesystem::path(*output)
                                       : std::filesystem::path(take_path).replace_extension("");
    if (!output)
        dir += "-robot";

    const std::string rate = args.value_or("--rate", "125");
    if (rate != "125" && rate != "500")
        throw UsageError("--rate: 125 or 500, not '" + rate + "'");
    robot::ControllerSettings settings;
    settings.period = rate == "125" ? 0.008 : 0.002;
    settings.servo.lookahead_time = args.number_or("--lookahead", 0.03, 0.03, 0.2);
    settings.servo.gain = args.number_or("--gain", 300, 100, 2000);
    settings.horizon = static_cast<int>(
        args.number_or("--horizon", robot::default_horizon(settings.period), 1, 50));

    const robot::TakeCues take = robot::read_take_cues(take_path);
    const std::filesystem::path urdf = args.value("--urdf")
                                           ? std::filesystem::path(*args.value("--urdf"))
                                           : paths::resource_path("robot/ur5.urdf");
    const robot::RobotModel model = robot::RobotModel::from_file(urdf);
    robot::KeyboardCalibration calibration;
    if (args.value("--keyboard"))
        calibration = robot::read_keyboard_file(*args.value("--keyboard"));
    robot::Kinematics kinematics(model);
    const robot::Keyboard keyboard(calibration, kinematics);

    const robot::TakeSimulation sim = robot::simulate_take(model, keyboard, take.cues, settings);

    std::filesystem::create_directories(dir);
    write_joints_csv(dir / "joints.csv", sim);
    write_keys_csv(dir / "keys.csv", sim);
    const PlotFiles plots = motion_plots(args, dir, sim, keyboard.geometry().white_key_width);

    double signed_sum = 0.0;
    for (const robot::StrokeOutcome& o : sim.strokes)
        if (o.all_sounded)
            signed_sum += *o.error;
    json strokes = json::array();
    for (const robot::StrokeOutcome& o : sim.strokes) {
        json sounded = json::array();
        for (const auto& t : o.sounded)
            sounded.push_back(optional_number(t));
        strokes.push_back({{"chord", std::string(music::name(o.plan.chord))},
                           {"intended", o.plan.intended},
                           {"planned_start", o.plan.start},
                           {"late", o.plan.late},
                           {"switch_keys", o.plan.move.keys},
                           {"switch_zeta", o.plan.move.zeta},
                           {"notes", {o.notes[0], o.notes[1], o.notes[2]}},
                           {"note_on", sounded},
                           {"contact", optional_number(o.contact)},
                           {"error", optional_number(o.error)}});
    }
    json files = {{"joints", (dir / "joints.csv").string()}, {"keys", (dir / "keys.csv").string()}};
    const json plot_info = plots_json(plots);
    const json summary = {
        {"take", take_path.string()},
        {"rate_hz", rate == "125" ? 125 : 500},
        {"period", settings.period},
        {"servo",
         {{"lookahead_time", settings.servo.lookahead_time}, {"gain", settings.servo.gain}}},
        {"mpc",
         {{"horizon", settings.horizon},
          {"tracking_weight", settings.tracking_weight},
          {"effort_weight", settings.effort_weight},
          {"acceleration_weight", settings.acceleration_weight}}},
        {"lead",
         {{"take", take.lead}, {"stroke", sim.stroke_lead}, {"required", sim.required_lead}}},
        {"strokes_planned", sim.strokes.size()},
        {"strokes_not_triads", take.not_triads},
        {"strokes_sounded", sim.strokes_sounded},
        {"late_strokes", sim.late_strokes},
        {"stray_notes", sim.stray_notes},
        {"dropped_cues", sim.dropped_cues},
        {"contact_error",
         {{"mean_abs", optional_number(sim.mean_abs_error)},
          {"max_abs", optional_number(sim.max_abs_error)},
          {"mean",
           sim.strokes_sounded > 0 ? json(signed_sum / sim.strokes_sounded) : json(nullptr)},
          {"definition", "first note-on of the stroke's three keys on the simulated keyboard "
                         "minus the time the take wanted the chord, over strokes whose three "
                         "notes all sounded (s)"}}},
        {"fault",
         sim.fault == robot::SafetyFault::None
             ? json(nullptr)
             : json({{"what", std::string(robot::describe(sim.fault))}, {"time", sim.fault_time}})},
        {"limit_violations", sim.violations},
        {"first_violation", sim.first_violation ? json({{"time", sim.first_violation->time},
                                                        {"what", sim.first_violation->what}})
                                                : json(nullptr)},
        {"files", files},
        {"plots", plot_info},
        {"strokes", strokes}};
    const auto json_path = dir / "robot_plan.json";
    std::ofstream(json_path) << summary.dump(2) << "\n";

    std::printf("%s: %zu strokes cued %.3f s ahead; the robot needs %.3f s (stroke %.3f s + the "
                "longest chord switch)\n",
                take_path.string().c_str(), sim.strokes.size(), take.lead, sim.required_lead,
                sim.stroke_lead);
    std::printf("%d Hz, MPC horizon %d, servoj lookahead %.3f s gain %.0f: %zu periods\n",
                rate == "125" ? 125 : 500, settings.horizon, settings.servo.lookahead_time,
                settings.servo.gain, sim.samples.size());
    std::printf("sounded %d of %zu strokes (%d planned late, %d stray notes)\n",
                sim.strokes_sounded, sim.strokes.size(), sim.late_strokes, sim.stray_notes);
    if (take.not_triads > 0)
        std::printf("left out %zu strokes of the take: their keys make none of the arm's seven "
                    "triads of C\n",
                    take.not_triads);
    if (sim.mean_abs_error)
        std::printf("key contact vs intended: mean |error| %.2f ms, max |error| %.2f ms\n",
                    *sim.mean_abs_error * 1000.0, *sim.max_abs_error * 1000.0);
    if (sim.fault != robot::SafetyFault::None)
        std::printf("FAULT at %.3f s: %s\n", sim.fault_time,
                    std::string(robot::describe(sim.fault)).c_str());
    else
        std::printf("no fault\n");
    std::printf("limit violations: %ld%s%s\n", sim.violations,
                sim.first_violation ? ", first: " : "",
                sim.first_violation ? sim.first_violation->what.c_str() : "");
    std::printf("wrote %s, %s, %s\n", (dir / "joints.csv").string().c_str(),
                (dir / "keys.csv").string().c_str(), json_path.string().c_str());
    print_plots(plots);
    return sim.fault == robot::SafetyFault::None && sim.violations == 0 ? 0 : 1;
}

const Registration registration{
    {"robot-plan", "plan and simulate the robot's motion for a rendered take", robot_plan}};

} // namespace

} // namespace duet::cli
