#include "engine/arm_link.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "engine/rehearsal.hpp"
#include "engine/session_plugins.hpp"
#include "jack/jack_error.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "midi/cue_lead.hpp"
#include "robot.lv2/robot_uris.hpp"

#include <cmath>
#include <cstdio>

namespace duet::engine {

namespace acc = duet::plugins::accompanist;
namespace met = duet::plugins::meter;
namespace rob = duet::plugins::robot;

std::string_view name(PartnerSource source) noexcept {
    switch (source) {
    case PartnerSource::chords:
        return "the chords";
    case PartnerSource::arm_keys:
        return "the arm's keys";
    case PartnerSource::piano:
        return "the piano";
    case PartnerSource::none:
        return "nothing";
    }
    return "nothing";
}

ArmLinkState derive_arm_link(const ArmView& view) {
    ArmLinkState s;
    const host::Instance* arm = view.arm;
    if (view.accompanist && arm && !arm->bypassed() && view.cues_reach_arm) {
        s.arm_active = true;
        s.mode = robot_mode_name(arm->control(rob::symbols::mode));
        const float required = arm->control(rob::symbols::lead);
        if (std::isfinite(required) && required > 0.0f) {
            s.required_lead = required;
            s.lead = midi::cue_lead::milliseconds(required) / 1000.0;
        }
        s.late_cues = arm->control(rob::symbols::late_cues);
        s.late_keys = arm->control(rob::symbols::late_keys);
        s.retimes = arm->control(rob::symbols::retimes);
        s.late_retimes = arm->control(rob::symbols::late_retimes);
    }
    if (!s.arm_active) {
        s.partner = PartnerSource::chords;
        if (view.accompanist)
            s.partner_port = port_name(view.accompanist_client, acc::symbols::chords_out);
    } else if (s.mode == "robot") {
        s.partner_port = view.piano_port;
        s.partner = s.partner_port.empty() ? PartnerSource::none : PartnerSource::piano;
    } else {
        s.partner = PartnerSource::arm_keys;
        s.partner_port = port_name(view.arm_client, rob::symbols::keys_out);
    }
    // A real arm's piano sounds by itself; otherwise the synth sounds the partner.
    if (s.partner == PartnerSource::chords || s.partner == PartnerSource::arm_keys)
        s.synth_port = s.partner_port;
    return s;
}

ArmLinkState ArmLink::derive() const {
    ArmView view;
    if (const host::JackInstance* accompanist = rehearsal_.accompanist()) {
        view.accompanist = accompanist;
        view.accompanist_client = accompanist->client_name();
    }
    if (const host::JackInstance* arm = rehearsal_.robot()) {
        view.arm = arm;
        view.arm_client = arm->client_name();
    }
    view.cues_reach_arm =
        view.accompanist && view.arm &&
        rehearsal_.graph().connected(port_name(view.accompanist_client, acc::symbols::cue_out),
                                     port_name(view.arm_client, rob::symbols::cue_in));
    view.piano_port = rehearsal_.piano_port();
    return derive_arm_link(view);
}

void ArmLink::feed(const std::string& destination, const std::string& wanted,
                   const std::vector<std::string>& managed) {
    jack::Client& graph = rehearsal_.graph();
    for (const std::string& source : managed)
        if (source != wanted && graph.connected(source, destination))
            graph.disconnect(source, destination);
    if (wanted.empty() || graph.connected(wanted, destination))
        return;
    try {
        graph.connect(wanted, destination);
    } catch (const jack::JackError&) {
        // A piano that is not plugged in: describe() says the partner is not connected, and
        // the next update tries again.
    }
}

void ArmLink::apply(const ArmLinkState& wanted) {
    if (host::JackInstance* accompanist = rehearsal_.accompanist()) {
        const auto lead = static_cast<float>(wanted.lead);
        if (accompanist->control(acc::symbols::lead) != lead)
            accompanist->set_control(acc::symbols::lead, lead);
        const float anticipate = wanted.arm_active ? 1.0f : 0.0f;
        if (accompanist->control(acc::symbols::anticipate) != anticipate)
            accompanist->set_control(acc::symbols::anticipate, anticipate);
    }
    std::vector<std::string> managed;
    if (host::JackInstance* accompanist = rehearsal_.accompanist())
        managed.push_back(accompanist->jack_port_name(acc::symbols::chords_out));
    if (host::JackInstance* arm = rehearsal_.robot())
        managed.push_back(arm->jack_port_name(rob::symbols::keys_out));
    if (!rehearsal_.piano_port().empty())
        managed.push_back(rehearsal_.piano_port());
    if (SynthClient* synth = rehearsal_.synth())
        feed(synth->midi_in(), wanted.synth_port, managed);
    if (host::JackInstance* meter = rehearsal_.meter())
        feed(meter->jack_port_name(met::symbols::partner_in), wanted.partner_port, managed);
}

bool ArmLink::update() {
    const ArmLinkState wanted = derive();
    apply(wanted);
    const bool changed = !applied_once_ || !(wanted == state_);
    state_ = wanted;
    applied_once_ = true;
    return changed;
}

std::string ArmLink::describe() const {
    std::string line = "partner: ";
    if (state_.partner_port.empty())
        line += std::string(name(state_.partner));
    else
        line += state_.partner_port + " (" + std::string(name(state_.partner)) + ")";
    if (state_.partner == PartnerSource::none)
        line += ": name the piano's MIDI output in the session (robot mode)";
    char lead[96];
    if (state_.arm_active)
        std::snprintf(lead, sizeof lead, "; arm in %s mode, lead %.3f s (the arm needs %.3f s)",
                      state_.mode.c_str(), state_.lead, state_.required_lead);
    else
        std::snprintf(lead, sizeof lead, "; no arm active, lead 0");
    line += lead;
    if (state_.late_cues > 0.0f)
        line += "; " + std::to_string(static_cast<long>(state_.late_cues)) + " cues came late";
    if (state_.late_keys > 0.0f)
        line += "; " + std::to_string(static_cast<long>(state_.late_keys)) +
                " keys went out a period late";
    if (state_.retimes > 0.0f || state_.late_retimes > 0.0f)
        line += "; " + std::to_string(static_cast<long>(state_.retimes)) + " strokes retimed (" +
                std::to_string(static_cast<long>(state_.late_retimes)) + " too late)";
    return line;
}

} // namespace duet::engine
