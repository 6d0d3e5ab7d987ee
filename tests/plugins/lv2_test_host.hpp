#pragma once

#include <array>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <lilv/lilv.h>
#include <lv2/atom/atom.h>
#include <lv2/log/log.h>
#include <lv2/urid/urid.h>
#include <lv2/worker/worker.h>

namespace duet::test {

/// A plain LV2 host for tests, over lilv: loads a plugin by URI from the bundles on
/// $LV2_PATH (set to the build tree's lv2/ folder when empty), instantiates it, connects a buffer
/// to every port and runs it in fixed periods, feeding queued MIDI to its atom inputs and
/// collecting the atoms its atom outputs write.
///
/// Features offered: urid:map and urid:unmap, (optionally) work:schedule, whose requests are
/// worked after each run and answered before the next, as a threaded host would, and
/// (optionally) log:log, whose messages the host keeps. Every run() and work_response() call is
/// made inside a CountAllocations window: allocations() says how many heap allocations the plugin
/// made on its audio thread. State is saved and restored through lilv, as jalv does.
class Lv2TestHost {
public:
    struct Options {
        double sample_rate = 48000.0;
        bool urid_map = true;
        bool worker = true;
        std::uint32_t atom_capacity = 8192; ///< bytes per atom port buffer
        /// Atom inputs start this many bytes into their 8-byte aligned buffers. 4 is what jalv
        /// 1.6.6 does (its sequences are only 4-byte aligned).
        std::uint32_t input_offset = 0;
        bool log = false; ///< offer log:log; its messages are kept in log_messages()
        /// Where lilv looks for bundles; empty: $LV2_PATH (the build tree's lv2/ when unset).
        std::string lv2_path;
    };

    /// One atom an output port wrote: its frame on the host's clock and the atom, header first.
    struct OutputAtom {
        std::uint64_t frame = 0;
        std::vector<std::uint8_t> bytes;
        const LV2_Atom& atom() const { return *reinterpret_cast<const LV2_Atom*>(bytes.data()); }
    };

    /// lilv_plugin_instantiate returned null.
    class InstantiationError : public std::runtime_error {
    public:
        using std::runtime_error::runtime_error;
    };

    /// Throws std::runtime_error naming the URI and LV2_PATH when the plugin is not found, and
    /// InstantiationError when it does not instantiate.
    Lv2TestHost(const std::string& plugin_uri, Options options);
    ~Lv2TestHost();
    Lv2TestHost(const Lv2TestHost&) = delete;
    Lv2TestHost& operator=(const Lv2TestHost&) = delete;

    /// Whether lilv_plugin_instantiate succeeds with these options (the instance is discarded).
    static bool instantiates(const std::string& plugin_uri, Options options);

    const LilvPlugin* plugin() const { return plugin_; }
    LilvWorld* world() const { return world_; }
    LilvInstance* instance() const { return instance_; }
    /// The features the plugin was instantiated with (null-terminated).
    const LV2_Feature* const* features() const { return feature_pointers_.data(); }
    LV2_URID map(const char* uri);
    /// What the plugin logged through log:log, one entry per message.
    const std::vector<std::string>& log_messages() const { return log_messages_; }

    /// The plugin's state as lilv saves it for jalv (the input control ports' values and the
    /// properties the plugin stores through state:interface, flagged POD and portable), in
    /// Turtle, with `uri` as its subject.
    std::string save_state(const std::string& uri = "urn:duet:test:state");
    /// Restores a state from save_state()'s Turtle: the plugin's properties, and the input
    /// control ports' values as well when `ports` (a host that keeps only the plugin's
    /// properties passes false).
    void restore_state(const std::string& turtle, bool ports);

    /// The value buffer of control port `symbol` (initially the port's default).
    float& control(const std::string& symbol);
    /// Capacity the host gives output port `symbol` from the next run on (up to
    /// Options::atom_capacity).
    void set_output_capacity(const std::string& symbol, std::uint32_t bytes);

    /// Activates the instance and restarts the host's clock at frame 0.
    void activate();
    void deactivate();

    /// A MIDI message for atom input `symbol` at `frame` on the host's clock (not yet run).
    void queue_midi(const std::string& symbol, std::uint64_t frame,
                    std::span<const std::uint8_t> bytes);
    /// Any atom for atom input `symbol` at `frame`: its type and body (e.g. an atom:Object's
    /// LV2_Atom_Object_Body and properties).
    void queue_atom(const std::string& symbol, std::uint64_t frame, LV2_URID type,
                    std::span<const std::uint8_t> body);
    /// A time:Position for atom input `symbol` at `frame`, saying the host's clock is at `frame`
    /// (time:frame) and runs (time:speed 1), as a host writes one after its clock jumped.
    void queue_position(const std::string& symbol, std::uint64_t frame);
    /// Runs `frames` frames in periods of `period` frames.
    void run(std::uint64_t frames, std::uint32_t period = 256);
    /// The host's clock moves on by `frames` without running the plugin (cycles an audio driver
    /// skipped). Atoms queued in them come at the first frame of the next period, late, as JACK
    /// delivers a skipped cycle's MIDI.
    void skip(std::uint64_t frames) { clock_ += frames; }
    std::uint64_t clock() const { return clock_; }

    /// The atoms output port `symbol` has written since the last call.
    std::vector<OutputAtom> take_output(const std::string& symbol);
    /// Allocations counted in run() and work_response() calls so far.
    std::size_t allocations() const { return allocations_; }
    /// Worker requests worked so far.
    std::size_t work_done() const { return work_done_; }

private:
    struct Port {
        std::uint32_t index = 0;
        bool input = false;
        bool atom = false;
        float control = 0.0f;
        std::vector<std::uint64_t> atom_buffer; ///< 8-byte aligned
        std::uint32_t output_capacity = 0;
        std::vector<OutputAtom> collected;
        std::uint32_t offset = 0; ///< bytes from the buffer's start to the sequence
        LV2_Atom_Sequence* sequence() {
            return reinterpret_cast<LV2_Atom_Sequence*>(
                reinterpret_cast<std::uint8_t*>(atom_buffer.data()) + offset);
        }
    };
    struct QueuedAtom {
        std::uint64_t frame;
        std::string symbol;
        LV2_URID type;
        std::vector<std::uint8_t> body;
    };
    /// Messages between run() and the worker, kept in preallocated storage so that schedule_work
    /// and respond do not allocate on the audio thread.
    class MessageQueue {
    public:
        bool push(std::uint32_t size, const void* data) noexcept;
        template <class Visit>
        void drain(Visit visit);

    private:
        std::array<std::uint8_t, 4096> bytes_{};
        std::array<std::uint32_t, 64> sizes_{};
        std::size_t count_ = 0;
        std::size_t used_ = 0;
    };

    Port& port(const std::string& symbol);
    void prepare_buffers(std::uint32_t frames);
    void collect_outputs();
    void do_work();
    static LV2_URID map_uri(LV2_URID_Map_Handle handle, const char* uri);
    static const char* unmap_uri(LV2_URID_Unmap_Handle handle, LV2_URID urid);
    static LV2_Worker_Status schedule_work(LV2_Worker_Schedule_Handle handle, std::uint32_t size,
                                           const void* data);
    static LV2_Worker_Status respond(LV2_Worker_Respond_Handle handle, std::uint32_t size,
                                     const void* data);
    static int log_printf(LV2_Log_Handle handle, LV2_URID type, const char* format, ...);
    static int log_vprintf(LV2_Log_Handle handle, LV2_URID type, const char* format, va_list args);
    static const void* port_value(const char* symbol, void* user_data, std::uint32_t* size,
                                  std::uint32_t* type);
    static void set_port_value(const char* symbol, void* user_data, const void* value,
                               std::uint32_t size, std::uint32_t type);

    Options options_;
    LilvWorld* world_ = nullptr;
    const LilvPlugin* plugin_ = nullptr;
    LilvInstance* instance_ = nullptr;
    const LV2_Worker_Interface* worker_ = nullptr;
    bool active_ = false;

    std::map<std::string, LV2_URID> urids_;
    std::vector<std::string> uris_; ///< uris_[urid − 1]
    LV2_URID_Map map_{this, map_uri};
    LV2_URID_Unmap unmap_{this, unmap_uri};
    LV2_Worker_Schedule schedule_{this, schedule_work};
    LV2_Log_Log log_{this, log_printf, log_vprintf};
    std::vector<std::string> log_messages_;
    std::string restore_problem_;
    std::vector<LV2_Feature> features_;
    std::vector<const LV2_Feature*> feature_pointers_;

    std::map<std::string, Port> ports_;
    std::vector<QueuedAtom> queued_;
    MessageQueue requests_;
    MessageQueue responses_;
    std::uint64_t clock_ = 0;
    std::size_t allocations_ = 0;
    std::size_t work_done_ = 0;
};

} // namespace duet::test
