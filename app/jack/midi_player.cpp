#include "jack/midi_player.hpp"

#include <limits>
#include <stdexcept>
#include <utility>

#include <jack/midiport.h>

namespace duet::jack {
namespace {

std::vector<MidiEvent> validated(std::vector<MidiEvent> events) {
    constexpr std::uint32_t max_offset = std::numeric_limits<std::int32_t>::max();
    for (std::size_t i = 0; i < events.size(); ++i) {
        const MidiEvent& event = events[i];
        const std::string where = "MidiPlayer: event " + std::to_string(i) + " at frame offset " +
                                  std::to_string(event.frame);
        if (event.size == 0 || event.size > MidiEvent::max_size)
            throw std::invalid_argument(where + " has " + std::to_string(event.size) +
                                        " bytes; a short MIDI message has 1 to 3");
        if (event.frame > max_offset)
            throw std::invalid_argument(where + " lies 2^31 frames or more after the start");
        if (i > 0 && event.frame < events[i - 1].frame)
            throw std::invalid_argument(where + " comes before the previous event (" +
                                        std::to_string(events[i - 1].frame) +
                                        "); events must be sorted by frame");
    }
    return events;
}

} // namespace

MidiPlayer::MidiPlayer(std::vector<MidiEvent> events, const std::string& client_name,
                       const std::string& server)
    : events_(validated(std::move(events))), client_(client_name, server),
      port_(client_.register_midi_output("midi_out")) {
    client_.activate(*this);
}

MidiPlayer::~MidiPlayer() {
    client_.deactivate();
}

void MidiPlayer::start_at(jack_nframes_t frame) {
    request({StartRequest::Kind::at_frame, frame});
}

void MidiPlayer::start_next_period() {
    request({StartRequest::Kind::next_period, 0});
}

void MidiPlayer::stop() {
    request({StartRequest::Kind::stop, 0});
}

void MidiPlayer::request(StartRequest start) {
    if (!client_.alive())
        throw JackError("MidiPlayer '" + client_.name() +
                        "' cannot start: its JACK server is gone");
    if (!requests_.try_push(start))
        throw JackError("MidiPlayer '" + client_.name() +
                        "' cannot start: " + std::to_string(requests_.capacity()) +
                        " earlier start requests are still waiting for the process thread");
}

std::optional<jack_nframes_t> MidiPlayer::start_frame() const {
    const std::uint64_t published = published_start_.load(std::memory_order_acquire);
    if ((published >> 32) == 0)
        return std::nullopt;
    return static_cast<jack_nframes_t>(published);
}

void MidiPlayer::process(jack_nframes_t frames) noexcept {
    void* buffer = port_.buffer(frames);
    jack_midi_clear_buffer(buffer);
    const jack_nframes_t period_start = jack_last_frame_time(client_.handle());

    while (const auto request = requests_.try_pop()) {
        // A restart releases what the previous playback left sounding, as a stop does.
        release_all(buffer);
        if (request->kind == StartRequest::Kind::stop) {
            if (playing_)
                stopped_.store(true, std::memory_order_release);
            playing_ = false;
            continue;
        }
        start_ = request->kind == StartRequest::Kind::next_period ? period_start : request->frame;
        cursor_ = 0;
        playing_ = true;
        ++playbacks_;
        played_.store(0, std::memory_order_release);
        stopped_.store(false, std::memory_order_release);
        published_start_.store(std::uint64_t{playbacks_} << 32 | start_, std::memory_order_release);
    }
    if (!playing_)
        return;

    std::size_t late = 0;
    std::size_t dropped = 0;
    const std::size_t first = cursor_;
    while (cursor_ < events_.size()) {
        const MidiEvent& event = events_[cursor_];
        // Frame times wrap at 2^32; the signed distance from this period's start tells where the
        // event falls as long as it lies within 2^31 frames of it.
        const auto ahead = static_cast<std::int32_t>(start_ + event.frame - period_start);
        if (ahead >= static_cast<std::int64_t>(frames))
            break;
        if (ahead < 0)
            ++late;
        const auto offset = static_cast<jack_nframes_t>(ahead < 0 ? 0 : ahead);
        if (jack_midi_event_write(buffer, offset, event.bytes.data(), event.size) != 0)
            ++dropped;
        else
            track(event);
        ++cursor_;
    }
    if (cursor_ == first)
        return;
    if (late != 0)
        late_.fetch_add(late, std::memory_order_release);
    if (dropped != 0)
        dropped_.fetch_add(dropped, std::memory_order_release);
    played_.store(cursor_, std::memory_order_release);
    if (cursor_ == events_.size())
        playing_ = false;
}

void MidiPlayer::track(const MidiEvent& event) noexcept {
    if (event.size < 3)
        return;
    const std::uint8_t status = event.bytes[0] & 0xF0;
    const std::size_t key = std::size_t(event.bytes[0] & 0x0F) * 128 + (event.bytes[1] & 0x7F);
    if (status == 0x90 && event.bytes[2] != 0) {
        if (sounding_[key] < 255)
            ++sounding_[key];
    } else if ((status == 0x80 || status == 0x90) && sounding_[key] > 0) {
        --sounding_[key];
    }
}

void MidiPlayer::release_all(void* buffer) noexcept {
    for (std::size_t key = 0; key < sounding_.size(); ++key) {
        if (sounding_[key] == 0)
            continue;
        // One note-off per note-on written (a key struck twice without release takes two).
        const std::uint8_t off[3] = {static_cast<std::uint8_t>(0x80 | (key / 128)),
                                     static_cast<std::uint8_t>(key % 128), 0};
        for (; sounding_[key] > 0; --sounding_[key])
            if (jack_midi_event_write(buffer, 0, off, sizeof off) != 0)
                dropped_.fetch_add(1, std::memory_order_release);
    }
}

} // namespace duet::jack
