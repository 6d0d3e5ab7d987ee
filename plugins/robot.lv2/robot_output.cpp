#include "robot_output.hpp"

#include "common/midi_input.hpp"
#include "robot/keyboard.hpp"
#include "robot/keyboard_file.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "robot_uris.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>
#include <string>

#include <lv2/atom/util.h>
#include <lv2/midi/midi.h>
#include <lv2/patch/patch.h>

namespace duet::plugins::robot {
namespace {

LV2_URID map_uri(const LV2_URID_Map& map, const char* uri) {
    return map.map(map.handle, uri);
}

std::unique_ptr<arm::ArmDriver> make_driver(const std::filesystem::path& urdf,
                                            const duet::robot::KeyboardCalibration& calibration) {
    const duet::robot::RobotModel model = duet::robot::RobotModel::from_file(urdf);
    duet::robot::Kinematics kinematics(model);
    const duet::robot::Keyboard keyboard(calibration, kinematics);
    return std::make_unique<arm::ArmDriver>(model, keyboard, arm::ArmDriverSettings{});
}

} // namespace

RobotOutput::RobotOutput(double sample_rate, const std::filesystem::path& bundle,
                         const LV2_URID_Map& map, LV2_Log_Log* log)
    : sample_rate_(sample_rate), urdf_(bundle / urdf_file),
      atom_sequence_(map_uri(map, LV2_ATOM__Sequence)),
      atom_object_(map_uri(map, LV2_ATOM__Object)), atom_string_(map_uri(map, LV2_ATOM__String)),
      atom_int_(map_uri(map, LV2_ATOM__Int)), atom_urid_(map_uri(map, LV2_ATOM__URID)),
      midi_event_(map_uri(map, LV2_MIDI__MidiEvent)), patch_set_(map_uri(map, LV2_PATCH__Set)),
      patch_property_(map_uri(map, LV2_PATCH__property)),
      patch_value_(map_uri(map, LV2_PATCH__value)), address_urids_(map),
      keyboard_(map_uri(map, uris::keyboard)), driver_(make_driver(urdf_, calibration_)),
      host_clock_(map), keys_out_(map) {
    lv2_log_logger_init(&logger_, const_cast<LV2_URID_Map*>(&map), log);
    arm::AddressRequest::from(driver_->address(), pending_address_);
    start_driver();
}

void RobotOutput::start_driver() {
    driver_->on_change([this](arm::LinkState state, std::string_view why) {
        // The control thread: LV2 log functions may be called from any non-real-time thread.
        const std::string text(why);
        if (state == arm::LinkState::Fault || state == arm::LinkState::ProtectiveStop ||
            state == arm::LinkState::Reconnecting || state == arm::LinkState::Disconnected)
            lv2_log_warning(&logger_, "Duet Robot: %s: %s\n", arm::describe(state).data(),
                            text.c_str());
        else
            lv2_log_note(&logger_, "Duet Robot: %s: %s\n", arm::describe(state).data(),
                         text.c_str());
    });
    driver_->start();
}

void RobotOutput::recalibrate(const duet::robot::KeyboardCalibration& calibration) {
    std::unique_ptr<arm::ArmDriver> next = make_driver(urdf_, calibration);
    driver_->stop();
    driver_ = std::move(next);
    calibration_ = calibration;
    // Everything the controls say goes to the new driver at the next run().
    mode_ = -1.0f;
    rate_ = 0.0f;
    estop_ = -1.0f;
    auto_reconnect_ = -1.0f;
    lookahead_ = -1.0f;
    gain_ = -1.0f;
    // ... and the clock, the host's or free-wheeling, is asked of it again.
    free_wheeling_ = false;
    clock_ = Clock::unset;
    start_driver();
    driver_->request_address(pending_address_);
    lv2_log_note(&logger_, "Duet Robot: a new keyboard calibration: the arm restarted with it\n");
}

RobotOutput::~RobotOutput() {
    driver_->stop();
}

void RobotOutput::connect(std::uint32_t port, void* data) noexcept {
    if (port < port_count)
        ports_[port] = data;
}

float RobotOutput::control(PortIndex port, float fallback) const noexcept {
    const auto* in = static_cast<const float*>(ports_[port]);
    return in != nullptr && std::isfinite(*in) ? *in : fallback;
}

void RobotOutput::activate() noexcept {
    last_period_start_ = -1.0;
    apply_controls();
}

void RobotOutput::apply_controls() noexcept {
    const float mode = std::round(control(port_mode, 0.0f));
    if (mode != mode_) {
        mode_ = mode;
        if (const auto m = arm::arm_mode_from_index(static_cast<int>(mode)))
            driver_->request_mode(*m);
    }
    const float rate = control(port_controller, 125.0f) >= 312.5f ? 500.0f : 125.0f;
    if (rate != rate_) {
        rate_ = rate;
        driver_->request_rate(rate);
    }
    const float estop = control(port_emergency_stop, 0.0f) > 0.5f ? 1.0f : 0.0f;
    if (estop != estop_) {
        estop_ = estop;
        driver_->set_emergency_stop(estop > 0.5f);
    }
    const float reconnect = control(port_auto_reconnect, 1.0f) > 0.5f ? 1.0f : 0.0f;
    if (reconnect != auto_reconnect_) {
        auto_reconnect_ = reconnect;
        driver_->set_auto_reconnect(reconnect > 0.5f);
    }
    const float lookahead = std::clamp(control(port_lookahead, 0.03f), 0.03f, 0.2f);
    const float gain = std::clamp(control(port_gain, 300.0f), 100.0f, 2000.0f);
    if (lookahead != lookahead_ || gain != gain_) {
        lookahead_ = lookahead;
        gain_ = gain;
        // The values as typed (0.03, not the float nearest it), as the driver's defaults are.
        const auto decimal = [](float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; };
        driver_->request_servo(decimal(lookahead), decimal(gain));
    }
    const bool reset = control(port_reset, 0.0f) > 0.5f;
    if (reset && !reset_was_high_)
        driver_->request_reset();
    reset_was_high_ = reset;
}

void RobotOutput::run(std::uint32_t frames) noexcept {
    // Free-wheeling, the arm is simulated on the host's clock: this period's cues go in at its
    // start, and the simulation is stepped over it at the end (blocking, as a host that runs
    // faster than real time allows).
    const bool free_wheeling = control(port_free_wheeling, 0.0f) > 0.5f;
    if (free_wheeling != free_wheeling_) {
        free_wheeling_ = free_wheeling;
        driver_->request_free_wheel(free_wheeling);
        if (free_wheeling)
            driver_->await_free_wheel(); // now() is then the stepped clock
        clock_ = Clock::unset;
    }
    apply_controls();
    // Live in simulation the arm keeps the host's clock too, stepped without waiting: its cycles
    // then fall where they fall offline. A real arm, or the emulator's, keeps real time.
    const Clock clock = free_wheeling_               ? Clock::free_wheeling
                        : mode_ == modes::simulation ? Clock::host
                                                     : Clock::steady;
    if (clock != clock_) {
        driver_->request_host_clock(clock == Clock::host);
        clock_ = clock;
        // The host's clock starts where the driver's is: the frames run from here on.
        clock_origin_ = driver_->now();
        frames_run_ = 0;
        host_clock_.reset();
    }
    // Cycles the host ran without this plugin (skipped) passed on its clock, and on the arm's.
    if (clock_ != Clock::steady)
        frames_run_ += static_cast<std::uint64_t>(std::max<std::int64_t>(
            host_clock_.skipped(static_cast<const LV2_Atom_Sequence*>(ports_[port_cue_in]),
                                static_cast<std::int64_t>(frames_run_)),
            0));
    // On the steady clock the driver's (once it has left the host's: until then the frames'),
    // else the frames run divided by the rate.
    const bool counting = clock_ != Clock::steady || driver_->host_clocked();
    const double period_start =
        counting ? clock_origin_ + static_cast<double>(frames_run_) / sample_rate_ : driver_->now();
    key_latency_ =
        mode_ == modes::robot && !free_wheeling_ ? 0.0 : static_cast<double>(frames) / sample_rate_;
    read_cues(frames, period_start);
    write_keys(frames, period_start);
    write_outputs();
    last_period_start_ = period_start;
    frames_run_ += frames;
    const double period_end = clock_origin_ + static_cast<double>(frames_run_) / sample_rate_;
    if (clock_ == Clock::free_wheeling)
        driver_->advance_to(period_end);
    else if (clock_ == Clock::host)
        driver_->post_advance(period_end);
}

void RobotOutput::read_cues(std::uint32_t frames, double period_start) noexcept {
    const auto* sequence = static_cast<const LV2_Atom_Sequence*>(ports_[port_cue_in]);
    // Settings first (patch:Set), then the notes. An object is copied out before it is read:
    // a host's sequence may be only 4-byte aligned.
    for_each_event(
        sequence, atom_sequence_, [this](const LV2_Atom_Event& event, const std::uint8_t* body) {
            if (event.body.type != atom_object_ ||
                event.body.size + sizeof(LV2_Atom) > patch_buffer_.size() ||
                event.body.size < sizeof(LV2_Atom_Object_Body))
                return;
            std::memcpy(patch_buffer_.data(), &event.body, sizeof(LV2_Atom));
            std::memcpy(patch_buffer_.data() + sizeof(LV2_Atom), body, event.body.size);
            const auto* object = reinterpret_cast<const LV2_Atom_Object*>(patch_buffer_.data());
            if (object->body.otype == patch_set_)
                patch(*object);
        });
    const ReadResult notes =
        read_notes_and_controllers(sequence, atom_sequence_, midi_event_, frames, cue_notes_);
    for (std::size_t i = 0; i < notes.count; ++i) {
        const midi::MidiEvent& e = cue_notes_[i];
        if (stream_lead_.read(e)) {
            if (const std::optional<midi::cue_lead::Retime> r = stream_lead_.take_retime()) {
                // The stroke it names was cued before it: the group in progress is complete.
                if (const auto group = chords_.finish())
                    cue(*group, period_start, group_lead_);
                retime(*r, e.frame, period_start);
            }
            continue;
        }
        const bool note_on = (e.bytes[0] & 0xF0) == 0x90 && e.bytes[2] > 0;
        if (!note_on)
            continue;
        // A group is known complete only at the next frame's note-on, after that frame's lead
        // has been read: the group goes with the lead that was in force when it began.
        const bool begins = chords_.begins_group(e.frame);
        if (const auto group = chords_.note_on(e.frame, e.bytes[1]))
            cue(*group, period_start, group_lead_);
        if (begins)
            group_lead_ = cue_lead();
    }
    if (const auto group = chords_.finish())
        cue(*group, period_start, group_lead_);
}

double RobotOutput::cue_lead() const noexcept {
    if (const std::optional<double> carried = stream_lead_.lead())
        return *carried;
    return std::max(0.0, static_cast<double>(control(port_cue_lead, 1.0f)));
}

void RobotOutput::cue(const CueGroup& group, double period_start, double lead) noexcept {
    if (!group.chord) {
        ++unplayable_;
        return;
    }
    const double arrival = arrival_at(group.frame, period_start);
    const double strike = strike_at(arrival, lead);
    if (strike - arrival < driver_->status().required_lead)
        ++late_;
    driver_->post_cue({*group.chord, strike}, arrival);
}

void RobotOutput::retime(const midi::cue_lead::Retime& retime, std::uint32_t frame,
                         double period_start) noexcept {
    // Both times reckoned as the cue's were, or the retime would not name its stroke.
    const double arrival = arrival_at(frame, period_start);
    driver_->post_retime(strike_at(arrival, retime.from), strike_at(arrival, retime.to), arrival);
}

double RobotOutput::arrival_at(std::uint32_t frame, double period_start) const noexcept {
    return period_start + static_cast<double>(frame) / sample_rate_;
}

double RobotOutput::strike_at(double arrival, double after) const noexcept {
    // What sounds of a simulated or emulated hand is keys_out, a period after the strike: the
    // hand strikes that much earlier, so that its keys sound when the cue said.
    return arrival + after - key_latency_;
}

void RobotOutput::patch(const LV2_Atom_Object& object) noexcept {
    const LV2_Atom* property = nullptr;
    const LV2_Atom* value = nullptr;
    lv2_atom_object_get(&object, patch_property_, &property, patch_value_, &value, 0);
    if (property == nullptr || value == nullptr || property->type != atom_urid_)
        return;
    const LV2_URID key = reinterpret_cast<const LV2_Atom_URID*>(property)->body;
    if (key == address_urids_.host && value->type == atom_string_) {
        const char* text = static_cast<const char*>(LV2_ATOM_BODY_CONST(value));
        const std::size_t size = ::strnlen(text, value->size);
        if (size == 0 || size >= pending_address_.host.size())
            return;
        pending_address_.host.fill('\0');
        std::memcpy(pending_address_.host.data(), text, size);
    } else if (value->type == atom_int_ &&
               (key == address_urids_.rtde_port || key == address_urids_.script_port ||
                key == address_urids_.dashboard_port)) {
        const std::int32_t port = reinterpret_cast<const LV2_Atom_Int*>(value)->body;
        if (port < 1 || port > 65535)
            return;
        auto& field = key == address_urids_.rtde_port     ? pending_address_.rtde_port
                      : key == address_urids_.script_port ? pending_address_.script_port
                                                          : pending_address_.dashboard_port;
        field = static_cast<std::uint16_t>(port);
    } else {
        return;
    }
    driver_->request_address(pending_address_);
}

void RobotOutput::write_keys(std::uint32_t frames, double period_start) noexcept {
    const double previous = last_period_start_ < 0.0 ? period_start : last_period_start_;
    const std::uint8_t channel = static_cast<std::uint8_t>(
        std::clamp(std::lround(control(port_channel, 1.0f)), 1L, 16L) - 1);
    // A key struck at k goes out in the period after the one k falls in, at its frame there. A
    // key struck after this period began (the hand's cycle reaches past it) waits for the next
    // period, and so do the keys after it, in order.
    std::size_t count = 0;
    std::uint32_t last_frame = 0;
    const auto emit = [&](const duet::robot::KeyEvent& key) {
        const double offset = (key.time - previous) * sample_rate_;
        const auto frame = static_cast<std::uint32_t>(
            std::clamp(std::lround(offset), 0L, static_cast<long>(frames == 0 ? 0 : frames - 1)));
        last_frame = std::max(last_frame, frame); // keep the ring's order
        midi::MidiEvent& e = keys_[count++];
        e.frame = last_frame;
        e.size = 3;
        e.bytes = {static_cast<std::uint8_t>((key.on ? 0x90 : 0x80) | channel),
                   static_cast<std::uint8_t>(std::clamp(key.note, 0, 127)),
                   static_cast<std::uint8_t>(key.on ? std::clamp(key.velocity, 1, 127) : 0)};
    };
    const std::array<duet::robot::KeyEvent, 32> waiting = held_keys_;
    const std::size_t waiting_count = held_count_;
    held_count_ = 0;
    // A key whose frame rounds to this period's first or later belongs to it (not to the last
    // frame of the one before).
    const long last_length = std::lround((period_start - previous) * sample_rate_);
    const auto take = [&](const duet::robot::KeyEvent& key) {
        const bool this_period = std::lround((key.time - previous) * sample_rate_) >= last_length;
        if ((held_count_ > 0 || this_period) && held_count_ < held_keys_.size())
            held_keys_[held_count_++] = key;
        else
            emit(key);
    };
    for (std::size_t i = 0; i < waiting_count && count < keys_.size(); ++i)
        take(waiting[i]);
    duet::robot::KeyEvent key;
    while (count < keys_.size() && driver_->pop_key(key))
        take(key);
    keys_out_.write(static_cast<LV2_Atom_Sequence*>(ports_[port_keys_out]),
                    std::span<const midi::MidiEvent>(keys_.data(), count));
}

void RobotOutput::set_output(PortIndex port, float value) noexcept {
    if (auto* out = static_cast<float*>(ports_[port]))
        *out = value;
}

void RobotOutput::write_outputs() noexcept {
    const arm::ArmStatus s = driver_->status();
    set_output(port_status, static_cast<float>(static_cast<int>(s.state)));
    set_output(port_lead, static_cast<float>(s.required_lead + key_latency_));
    for (std::uint32_t j = 0; j < 6; ++j)
        set_output(static_cast<PortIndex>(port_joint_1 + j), static_cast<float>(s.q[j]));
    set_output(port_cues, static_cast<float>(s.cues));
    set_output(port_cues_dropped, static_cast<float>(s.cues_dropped + unplayable_));
    set_output(port_late_cues, static_cast<float>(late_));
    set_output(port_late_keys, static_cast<float>(s.keys_late));
    set_output(port_retimes, static_cast<float>(s.retimes));
    set_output(port_late_retimes, static_cast<float>(s.retimes_refused));
    set_output(port_connections, static_cast<float>(s.connections));
}

LV2_State_Status RobotOutput::save(LV2_State_Store_Function store,
                                   LV2_State_Handle handle) const noexcept {
    try {
        const LV2_State_Status saved =
            save_address(address_urids_, driver_->address(), store, handle);
        if (saved != LV2_STATE_SUCCESS)
            return saved;
        const std::string keyboard = duet::robot::serialize_keyboard(calibration_);
        return store(handle, keyboard_, keyboard.c_str(), keyboard.size() + 1, atom_string_,
                     LV2_STATE_IS_POD | LV2_STATE_IS_PORTABLE);
    } catch (...) {
        return LV2_STATE_ERR_UNKNOWN;
    }
}

LV2_State_Status RobotOutput::restore(LV2_State_Retrieve_Function retrieve,
                                      LV2_State_Handle handle) noexcept {
    try {
        const auto address =
            restore_address(address_urids_, pending_address_.address(), retrieve, handle);
        if (address && arm::AddressRequest::from(*address, pending_address_))
            driver_->request_address(pending_address_);
        std::size_t size = 0;
        std::uint32_t type = 0, flags = 0;
        const void* keyboard = retrieve(handle, keyboard_, &size, &type, &flags);
        if (keyboard == nullptr)
            return LV2_STATE_SUCCESS;
        if (type != atom_string_) {
            lv2_log_error(&logger_, "Duet Robot: the keyboard calibration is not a string\n");
            return LV2_STATE_ERR_BAD_TYPE;
        }
        const auto* text = static_cast<const char*>(keyboard);
        try {
            const duet::robot::KeyboardCalibration calibration = duet::robot::parse_keyboard(
                std::string(text, strnlen(text, size)), "the keyboard calibration");
            if (!(duet::robot::serialize_keyboard(calibration) ==
                  duet::robot::serialize_keyboard(calibration_)))
                recalibrate(calibration);
        } catch (const duet::robot::KeyboardFileError& e) {
            lv2_log_error(&logger_, "Duet Robot: %s; the arm keeps its calibration\n", e.what());
            return LV2_STATE_ERR_BAD_TYPE;
        }
        return LV2_STATE_SUCCESS;
    } catch (...) {
        return LV2_STATE_ERR_UNKNOWN;
    }
}

} // namespace duet::plugins::robot
