#pragma once

#include "host/host_error.hpp"
#include "host/host_features.hpp"
#include "host/midi_bridge.hpp"
#include "host/plugin_log.hpp"
#include "host/port_info.hpp"
#include "host/worker.hpp"
#include "host/world.hpp"
#include "jack/client.hpp"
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

/// How to run an instance.
struct InstanceOptions {
    std::string server;      ///< JACK server; empty: the default one ($JACK_DEFAULT_SERVER)
    std::string client_name; ///< empty: the plugin's doap:name (JACK may append a suffix)
    /// Bytes of each atom port's buffer when its rsz:minimumSize asks for no more.
    std::uint32_t atom_capacity = 8192;
    std::size_t control_queue = 1024; ///< control changes in flight to the audio thread
    LogSink log_sink;                 ///< empty: lines on stderr
};

/// One LV2 plugin instance, running as its own JACK client, as jalv runs one.
///
/// The JACK client is named after the plugin's doap:name ("Duet Accompanist"); each audio and CV
/// port becomes a JACK audio port and each atom port that supports midi:MidiEvent a JACK MIDI
/// port, named after the port's symbol ("Duet Accompanist:melody_in"). Control ports have no JACK
/// port: set_control() and control() reach them. Other atom ports get an empty sequence (inputs)
/// or a buffer whose contents are dropped (outputs).
///
/// Threads. The owner's thread (the GUI's: one non-real-time thread) makes the instance and
/// calls its methods; World is used from the same thread. The JACK process thread runs the
/// plugin once per period at JACK's buffer size: it applies the queued control changes (a
/// lock-free SPSC ring of (port, value), drained at the start of the period), converts JACK MIDI
/// into atom sequences with the events' frames, runs the plugin, delivers worker responses,
/// converts the output sequences' midi:MidiEvent atoms back to JACK MIDI (dropping and counting
/// what does not fit) and publishes control outputs into atomics. It never allocates, locks or
/// throws. A helper thread per instance runs the plugin's worker (when it has one) and writes
/// its log.
///
/// Pausing. Where the LV2 threading rules forbid calling the plugin concurrently with run()
/// (state restore without state:threadSafeRestore, deactivate and activate around a buffer-size
/// change) the instance pauses processing: the owner raises a flag and waits until the process
/// callback is out of the plugin; the callback sees the flag and outputs silence (empty MIDI)
/// instead of running the plugin, until the flag drops. No lock is ever taken on the audio
/// thread.
///
/// Buffer-size changes. JACK's buffer-size callback pauses the instance, deactivates the plugin,
/// updates the block length in the options (calling the options interface when the plugin has
/// one), and activates it again. Plugins reset their running state on activate (the accompanist
/// ends its phrase). Periods whose length differs from the block length the plugin was told
/// are skipped (silence) and counted.
class PluginInstance final : private jack::ProcessHandler {
public:
    /// Instantiates plugin `uri` from `world` at JACK's sample rate and block length, opens its
    /// JACK client with its ports and activates it. Throws PluginNotFound, MissingFeature,
    /// InstantiationError (naming the plugin), jack::JackError (naming the client and server: no
    /// server, a port that cannot be registered) or HostError; on any of them, nothing is left
    /// behind (no JACK client, no instance).
    PluginInstance(World& world, const std::string& uri, InstanceOptions options = {});
    ~PluginInstance();
    PluginInstance(const PluginInstance&) = delete;
    PluginInstance& operator=(const PluginInstance&) = delete;

    const std::string& uri() const { return uri_; }
    /// The plugin's doap:name.
    const std::string& name() const { return name_; }
    jack::Client& client() { return client_; }
    /// The name JACK gave the client.
    const std::string& client_name() const { return client_.name(); }

    const std::vector<PortInfo>& ports() const { return ports_; }
    /// The port of symbol `symbol`; throws HostError naming it when there is none.
    const PortInfo& port(const std::string& symbol) const;
    /// The full JACK name of the port of symbol `symbol` ("Duet Accompanist:melody_in"); throws
    /// HostError when that port has no JACK port (a control port, or a non-MIDI atom port).
    std::string jack_port_name(const std::string& symbol) const;

    /// Queues `value` for input control port `symbol` (or index `index`); the audio thread
    /// applies it at the start of its next period, and control() returns it at once. Throws
    /// HostError when the port is not an input control port or the queue is full (the audio
    /// thread is not taking changes: its server has stopped). Values are not clamped.
    void set_control(const std::string& symbol, float value);
    void set_control(std::uint32_t index, float value);
    /// The latest value of control port `symbol` (or index): for inputs the last set (or
    /// restored) value, for outputs what the plugin wrote in the latest period.
    float control(const std::string& symbol) const;
    float control(std::uint32_t index) const;
    /// Control changes queued but not yet applied by the audio thread.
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
    /// One string property (atom:String) of the plugin's state: what its state:interface save()
    /// stores now under `property_uri`; nullopt when the plugin has no state interface or does
    /// not store that property as a string. Safe while running, as save_state() is.
    std::optional<std::string> state_string(const std::string& property_uri) const;
    /// Restores the one string property `property_uri` through the plugin's state:interface
    /// restore(), which is given nothing else (a plugin keeps what it is not given), with the
    /// same pause as restore_state(). Throws StateError when the plugin has no state interface
    /// or its restore() fails.
    void restore_state_string(const std::string& property_uri, const std::string& value);

    /// The plugin's presets, sorted by label.
    std::vector<PresetInfo> presets() const;
    /// Loads preset `uri` (one of presets()) as restore_state() restores a state; throws
    /// StateError when it cannot be loaded.
    void load_preset(const std::string& uri);

    /// The block length the plugin runs at (JACK's buffer size).
    std::uint32_t block_length() const { return block_length_.load(std::memory_order_acquire); }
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
    /// Log messages from the audio thread lost because the log's ring was full.
    std::size_t log_dropped() const { return log_.dropped(); }
    /// Whether the plugin's restore is thread-safe (state:threadSafeRestore).
    bool thread_safe_restore() const { return thread_safe_restore_; }

private:
    struct InstanceDeleter {
        void operator()(LilvInstance* instance) const { lilv_instance_free(instance); }
    };
    /// While it lives, the audio thread does not run the plugin.
    class Pause {
    public:
        explicit Pause(PluginInstance& instance);
        ~Pause();
        Pause(const Pause&) = delete;
        Pause& operator=(const Pause&) = delete;

    private:
        PluginInstance& instance_;
    };

    void process(jack_nframes_t frames) noexcept override;
    /// Empties the output ports' buffers (MIDI cleared, audio zeroed); with `all_notes_off`, each
    /// MIDI output then carries All Notes Off (CC 123) on its 16 channels.
    void silence_outputs(jack_nframes_t frames, bool all_notes_off) noexcept;
    void skip_period(jack_nframes_t frames) noexcept;
    void bypass_period(jack_nframes_t frames) noexcept;
    static int on_buffer_size(jack_nframes_t frames, void* self) noexcept;
    void change_block_length(jack_nframes_t frames);
    void connect_buffers();
    void register_jack_ports();
    void restore(const LilvState* state);
    std::uint32_t index_of(const std::string& symbol) const;
    LV2_Atom_Sequence* sequence(std::uint32_t index) noexcept {
        return reinterpret_cast<LV2_Atom_Sequence*>(atom_buffers_[index].get());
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
    std::vector<PortInfo> ports_;
    bool thread_safe_restore_ = false;
    AtomUrids atom_urids_;
    LV2_URID atom_float_ = 0;

    PluginLog log_;
    Worker worker_;
    jack::Client client_;
    std::unique_ptr<HostFeatures> features_;

    // Port storage, by port index: control values (the plugin's buffers), their published copies,
    // atom buffers (8-byte aligned) and their capacities, JACK ports.
    std::vector<float> control_values_;
    std::unique_ptr<std::atomic<float>[]> published_;
    std::vector<std::unique_ptr<std::uint64_t[]>> atom_buffers_;
    std::vector<std::uint32_t> atom_capacity_;
    std::vector<std::optional<jack::Port>> jack_ports_;
    rt::SpscRing<ControlChange> controls_;
    std::mutex control_producer_; ///< one producer at a time into controls_ (non-real-time side)
    /// Held (non-real-time side) by whatever pauses and calls the plugin's instantiation-class
    /// functions: restore, preset loading, the buffer-size change.
    std::mutex instance_mutex_;
    mutable std::vector<float> saved_values_; ///< save_state's snapshot of the control values
    std::string restore_problem_;             ///< set_port_value's complaint during a restore

    std::unique_ptr<LilvInstance, InstanceDeleter> instance_;
    bool plugin_active_ = false;
    const void* options_interface_ = nullptr;

    std::atomic<std::uint32_t> block_length_{0};
    std::atomic<int> pause_requests_{0};
    std::atomic<bool> in_process_{false};
    std::atomic<bool> bypass_{false};
    bool bypassing_ = false; ///< the process thread's: the last period was bypassed
    // The process thread's: the host's clock (JACK's frame time in 64 bits) and whether the
    // plugin ran the last period, so knows where the clock is.
    bool clock_started_ = false;
    bool clock_known_ = false;
    std::int64_t clock_ = 0;
    jack_nframes_t last_period_start_ = 0;
    jack_nframes_t last_frames_ = 0;
    std::atomic<std::uint64_t> periods_{0};
    std::atomic<std::uint64_t> skipped_{0};
    std::atomic<std::size_t> midi_dropped_{0};
    std::atomic<std::size_t> not_midi_{0};
};

} // namespace duet::host
