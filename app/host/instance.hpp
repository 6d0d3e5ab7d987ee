#pragma once

#include "host/atom_sequences.hpp"
#include "host/byte_ring.hpp"
#include "host/host_error.hpp"
#include "host/host_features.hpp"
#include "host/parameter_info.hpp"
#include "host/plugin_log.hpp"
#include "host/port_info.hpp"
#include "host/worker.hpp"
#include "host/world.hpp"
#include "rt/spsc_ring.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <lilv/lilv.h>

namespace duet::host {

/// A preset of a plugin (pset:Preset), for a presets menu.
struct PresetInfo {
    std::string uri;
    std::string label; ///< rdfs:label; the URI when it has none
};

/// A control input's new value, on its way to the audio thread.
struct ControlChange {
    std::uint32_t index = 0;
    float value = 0.0f;
};

/// How to run an instance, whatever runs it.
struct InstanceOptions {
    std::string server;      ///< JACK server (JackInstance); empty: the default one
    std::string client_name; ///< empty: the plugin's doap:name (JACK may append a suffix)
    /// Bytes of each atom port's buffer when its rsz:minimumSize asks for no more.
    std::uint32_t atom_capacity = 8192;
    std::size_t control_queue = 1024; ///< control changes in flight to the audio thread
    LogSink log_sink;                 ///< empty: lines on stderr
    /// Bytes of each of the worker's rings (requests, responses; at least 8): a request or
    /// response that does not fit is refused (work_refused()), as in a host whose queue is full.
    std::size_t worker_queue = 65536;
    /// Bytes into their 8-byte aligned buffers at which atom inputs begin: 0, or 4 to hand the
    /// plugin sequences only 4-byte aligned, as jalv 1.6.6 does, so that a plugin can be tested
    /// against such hosts (the host's appends, atom_sequences.hpp, write byte-wise). Throws
    /// HostError for other values.
    std::uint32_t atom_input_offset = 0;
};

/// What a backend gives an Instance each period: the buffers behind its ports. Called from the
/// thread that runs the instance (JACK's process thread, or an offline render's); never
/// allocates, locks or throws.
class PortIo {
public:
    virtual ~PortIo() = default;
    /// The audio or CV buffer of port `index` for this period (`frames` floats), or null when
    /// the port has none (the plugin is then given none to read or write).
    virtual float* audio(std::uint32_t index, std::uint32_t frames) noexcept = 0;
    /// Appends to input `sequence` the MIDI that reached atom input `index` this period.
    virtual void midi_in(std::uint32_t index, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                         MidiCounts& counts) noexcept = 0;
    /// The bytes atom output `index` may fill this period, its atom header included: at most
    /// `capacity`, its buffer's size (the plugin is handed a chunk that large). A backend whose
    /// destination holds less may say so; by default, the whole buffer.
    virtual std::uint32_t atom_out_capacity(std::uint32_t /*index*/,
                                            std::uint32_t capacity) noexcept {
        return capacity;
    }
    /// Takes what atom output `index` holds once the period is over: what the plugin wrote, or,
    /// in a period it was not run, nothing (or All Notes Off, the first period it is bypassed).
    virtual void atom_out(std::uint32_t index, const LV2_Atom_Sequence* sequence,
                          std::uint32_t capacity, std::uint32_t frames,
                          MidiCounts& counts) noexcept = 0;
};

/// How an instance is run: by JACK at the pace of the sound card, or offline, faster than real
/// time.
enum class Pace {
    live,       ///< the worker on its own thread; lv2:freeWheeling 0
    free_wheel, ///< the worker synchronous, so a render comes out the same every time;
                ///< lv2:freeWheeling 1
};

/// One LV2 plugin instance and its ports, as a host core holds it (jalv's instance): the lilv
/// instance, the buffers behind every port, the features (URID map, log, worker, options), the
/// control queue, state, presets and bypass. It is not tied to any audio system: a backend runs
/// it by calling process() once a period with the buffers of its ports (PortIo): JackInstance
/// makes it a JACK client; OfflineGraph runs several, connected, from a simulated clock.
///
/// Threads. The owner's thread (one non-real-time thread: the GUI's, the headless loop, an
/// offline render) makes the instance and calls its methods; World is used from the same thread.
/// The process thread calls process(): it applies the queued control changes (a lock-free SPSC
/// ring of (port, value), drained at the start of the period), tells the plugin where the host's
/// clock is when it moved, fills the input sequences through the backend, runs the plugin,
/// delivers worker responses, hands the outputs to the backend and publishes control outputs into
/// atomics. It never allocates, locks or throws. A helper thread per instance runs the plugin's
/// worker (live, when it has one) and writes its log.
///
/// Pausing. Where the LV2 threading rules forbid calling the plugin concurrently with run()
/// (state restore without state:threadSafeRestore, deactivate and activate around a block-length
/// change) the instance pauses processing: the owner raises a flag and waits until process() is
/// out of the plugin; process() sees the flag and outputs silence (empty MIDI) instead of running
/// the plugin, until the flag drops. No lock is ever taken on the process thread.
///
/// Block length. set_block_length() pauses the instance, deactivates the plugin, updates the
/// block length in the options (calling the options interface when the plugin has one), and
/// activates it again. Plugins reset their running state on activate (the accompanist ends its
/// phrase). Periods whose length differs from the block length the plugin was told are skipped
/// (silence) and counted.
class Instance {
public:
    /// The largest patch:Set message (header, property and value) set_parameter() sends.
    static constexpr std::uint32_t kPatchMessageBytes = 2048;

    /// Instantiates plugin `uri` from `world` at `sample_rate` and `block_length` and activates
    /// it. Throws PluginNotFound, MissingFeature, InstantiationError (naming the plugin) or
    /// HostError; on any of them, nothing is left behind.
    Instance(World& world, const std::string& uri, double sample_rate, std::uint32_t block_length,
             const InstanceOptions& options = {}, Pace pace = Pace::live);
    virtual ~Instance();
    Instance(const Instance&) = delete;
    Instance& operator=(const Instance&) = delete;

    const std::string& uri() const { return uri_; }
    /// The plugin's doap:name.
    const std::string& name() const { return name_; }
    double sample_rate() const { return sample_rate_; }
    Pace pace() const { return pace_; }

    const std::vector<PortInfo>& ports() const { return ports_; }
    /// The port of symbol `symbol`; throws HostError naming it when there is none.
    const PortInfo& port(const std::string& symbol) const;

    /// Queues `value` for input control port `symbol` (or index `index`); the process thread
    /// applies it at the start of its next period, and control() returns it at once. Throws
    /// HostError when the port is not an input control port or the queue is full (the process
    /// thread is not taking changes: its server has stopped). Values are not clamped.
    void set_control(const std::string& symbol, float value);
    void set_control(std::uint32_t index, float value);
    /// The latest value of control port `symbol` (or index): for inputs the last set (or
    /// restored) value, for outputs what the plugin wrote in the latest period.
    float control(const std::string& symbol) const;
    float control(std::uint32_t index) const;
    /// Control changes queued but not yet applied by the process thread.
    std::size_t pending_control_changes() const { return controls_.size(); }

    /// The instance's state in Turtle (lilv_state_to_string): the input control ports' values and
    /// the properties the plugin saves through state:interface (POD and portable), with `uri` as
    /// the state's subject. Safe while running: LV2 lets save() run concurrently with run().
    std::string save_state(const std::string& uri = "urn:duet:state") const;
    /// Restores a state made by save_state() (of an instance of the same plugin): the plugin's
    /// properties through lilv_state_restore and the control values through the control queue.
    /// Without state:threadSafeRestore, processing is paused around the plugin's restore (and the
    /// worker's work() is held off). Throws StateError when the text does not parse or is the
    /// state of another plugin.
    void restore_state(const std::string& turtle);
    /// Restores only the plugin's properties of such a state, not its control values (the
    /// controls keep theirs), as a host that keeps the controls itself does; pauses and throws as
    /// restore_state() does.
    void restore_properties(const std::string& turtle);
    /// One string property (atom:String) of the plugin's state: what its state:interface save()
    /// stores now under `property_uri`; nullopt when the plugin has no state interface or does
    /// not store that property as a string. Safe while running, as save_state() is.
    std::optional<std::string> state_string(const std::string& property_uri) const;
    /// Restores the one string property `property_uri` through the plugin's state:interface
    /// restore(), which is given nothing else (a plugin keeps what it is not given), with the
    /// same pause as restore_state(). Throws StateError when the plugin has no state interface
    /// or its restore() fails.
    void restore_state_string(const std::string& property_uri, const std::string& value);

    /// The plugin's parameters (patch:writable), by URI.
    const std::vector<ParameterInfo>& parameters() const { return parameters_; }
    /// Sends patch:Set of parameter `uri` (one of parameters()) to `value`, as jalv does: a
    /// message on a lock-free ring that the process thread appends, at frame 0 before anything
    /// else, to the input that takes patch messages, in the next period the plugin runs (it
    /// waits while the plugin is paused or bypassed). Throws HostError when `uri` is not one of
    /// parameters(), the value is of another type or out of range, no input takes patch
    /// messages, or the ring is full (the process thread is not running).
    void set_parameter(const std::string& uri, const ParameterValue& value);
    /// Parameter `uri`'s value as the plugin's state:interface save() stores it now; nullopt when
    /// it stores none (or of another type). Safe while running, as save_state() is.
    std::optional<ParameterValue> parameter(const std::string& uri) const;
    /// patch:Set messages sent but not yet given to the plugin.
    bool parameter_changes_pending() const { return !patch_messages_.empty(); }
    /// patch:Set messages dropped for lack of room in the input sequence.
    std::size_t parameter_messages_dropped() const {
        return patch_dropped_.load(std::memory_order_relaxed);
    }

    /// The plugin's presets, sorted by label.
    std::vector<PresetInfo> presets() const;
    /// Loads preset `uri` (one of presets()) as restore_state() restores a state; throws
    /// StateError when it cannot be loaded.
    void load_preset(const std::string& uri);

    /// The block length the plugin runs at.
    std::uint32_t block_length() const { return block_length_.load(std::memory_order_acquire); }
    /// Tells the plugin its block length is now `frames` (see the class comment). Owner's thread.
    void set_block_length(std::uint32_t frames);
    /// Periods the plugin has run, and periods skipped (paused, or not at the block length).
    std::uint64_t periods() const { return periods_.load(std::memory_order_acquire); }
    std::uint64_t skipped_periods() const { return skipped_.load(std::memory_order_relaxed); }

    /// Bypass, for plugins with or without an lv2:enabled port: while bypassed the plugin is
    /// not run; its outputs are silent (audio zero, MIDI empty), except that the first bypassed
    /// period sends All Notes Off (CC 123) on the 16 channels of every MIDI output, so nothing
    /// it started keeps sounding downstream. Control changes still reach its inputs. Lock-free;
    /// takes effect at the next period.
    void set_bypassed(bool bypassed) { bypass_.store(bypassed, std::memory_order_release); }
    bool bypassed() const { return bypass_.load(std::memory_order_acquire); }
    /// MIDI events lost for lack of room (either way), and output atoms that were not MIDI.
    std::size_t midi_dropped() const { return midi_dropped_.load(std::memory_order_relaxed); }
    std::size_t non_midi_output_events() const { return not_midi_.load(std::memory_order_relaxed); }
    /// Worker requests the plugin's work() has handled, and requests refused (queue full).
    std::size_t work_done() const { return worker_.worked(); }
    std::size_t work_refused() const { return worker_.refused(); }
    /// Log messages from the process thread lost because the log's ring was full.
    std::size_t log_dropped() const { return log_.dropped(); }
    /// Writes the log lines the process thread queued (the worker's thread does it every 20 ms;
    /// an offline render that outruns it may call this too). Owner's thread.
    void flush_log() { log_.flush(); }
    /// Whether the plugin's restore is thread-safe (state:threadSafeRestore).
    bool thread_safe_restore() const { return thread_safe_restore_; }

    /// The URIDs of the atoms the process thread reads and writes (for a backend's conversions).
    const AtomUrids& atom_urids() const noexcept { return atom_urids_; }

    /// Process thread: runs one period of `frames` frames beginning at `clock`, the host's clock
    /// (a frame count that only grows while the transport rolls). When `clock` is not where the
    /// last period left it (the first period, cycles the backend skipped, periods this instance
    /// missed), and after the plugin was activated again, every input that supports
    /// time:Position is told where it is.
    void process(std::uint32_t frames, std::int64_t clock, PortIo& io) noexcept;

private:
    struct InstanceDeleter {
        void operator()(LilvInstance* instance) const { lilv_instance_free(instance); }
    };
    /// While it lives, the process thread does not run the plugin.
    class Pause {
    public:
        explicit Pause(Instance& instance);
        ~Pause();
        Pause(const Pause&) = delete;
        Pause& operator=(const Pause&) = delete;

    private:
        Instance& instance_;
    };

    /// A period the plugin is not run: audio outputs zeroed, atom outputs empty (with
    /// `all_notes_off`, each MIDI output carries All Notes Off (CC 123) on its 16 channels),
    /// handed to the backend.
    void silence_outputs(std::uint32_t frames, bool all_notes_off, PortIo& io) noexcept;
    void connect_buffers();
    /// Process thread: appends the patch messages waiting on the ring to `sequence`, at frame 0.
    void append_patch_messages(LV2_Atom_Sequence* sequence, std::uint32_t capacity) noexcept;
    /// Restores `state`: the plugin's properties, and with `port_values` its control values.
    void restore(const LilvState* state, bool port_values = true);
    std::uint32_t index_of(const std::string& symbol) const;
    LV2_Atom_Sequence* sequence(std::uint32_t index) noexcept {
        auto* bytes = reinterpret_cast<std::uint8_t*>(atom_buffers_[index].get());
        return reinterpret_cast<LV2_Atom_Sequence*>(
            ports_[index].is_input() ? bytes + options_.atom_input_offset : bytes);
    }
    static const void* get_port_value(const char* symbol, void* self, std::uint32_t* size,
                                      std::uint32_t* type);
    static void set_port_value(const char* symbol, void* self, const void* value,
                               std::uint32_t size, std::uint32_t type);

    World& world_;
    const LilvPlugin* plugin_;
    std::string uri_;
    std::string name_;
    InstanceOptions options_;
    double sample_rate_;
    Pace pace_;
    std::vector<PortInfo> ports_;
    bool thread_safe_restore_ = false;
    AtomUrids atom_urids_;
    LV2_URID atom_float_ = 0;

    PluginLog log_;
    Worker worker_;
    std::unique_ptr<HostFeatures> features_;

    // Port storage, by port index: control values (the plugin's buffers), their published copies,
    // atom buffers (8-byte aligned, one word more than their capacities, for
    // InstanceOptions::atom_input_offset) and their capacities.
    std::vector<float> control_values_;
    std::unique_ptr<std::atomic<float>[]> published_;
    std::vector<std::unique_ptr<std::uint64_t[]>> atom_buffers_;
    std::vector<std::uint32_t> atom_capacity_;
    rt::SpscRing<ControlChange> controls_;
    std::mutex control_producer_; ///< one producer at a time into controls_ (non-real-time side)
    /// Held (non-real-time side) by whatever pauses and calls the plugin's instantiation-class
    /// functions: restore, preset loading, the block-length change.
    std::mutex instance_mutex_;
    mutable std::vector<float> saved_values_; ///< save_state's snapshot of the control values
    std::string restore_problem_;             ///< set_port_value's complaint during a restore

    // Parameters: their descriptions, the input that takes patch messages, the ring of forged
    // patch:Set atoms to it (one producer at a time), and the process thread's copy of one.
    std::vector<ParameterInfo> parameters_;
    std::optional<std::uint32_t> patch_port_;
    ByteRing patch_messages_{16384};
    std::mutex patch_producer_;
    std::unique_ptr<std::uint64_t[]> patch_message_;
    std::atomic<std::size_t> patch_dropped_{0};

    std::unique_ptr<LilvInstance, InstanceDeleter> instance_;
    bool plugin_active_ = false;
    const void* options_interface_ = nullptr;

    std::atomic<std::uint32_t> block_length_{0};
    std::atomic<int> pause_requests_{0};
    std::atomic<bool> in_process_{false};
    std::atomic<bool> bypass_{false};
    bool bypassing_ = false; ///< the process thread's: the last period was bypassed
    /// The process thread's: whether the plugin knows where the clock is (it ran the last
    /// period), and where that period left it.
    bool clock_known_ = false;
    std::int64_t next_clock_ = 0;
    /// Raised when the plugin was activated again (set_block_length): the next period tells it
    /// where the clock is.
    std::atomic<bool> tell_clock_{false};
    std::atomic<std::uint64_t> periods_{0};
    std::atomic<std::uint64_t> skipped_{0};
    std::atomic<std::size_t> midi_dropped_{0};
    std::atomic<std::size_t> not_midi_{0};
};

} // namespace duet::host
