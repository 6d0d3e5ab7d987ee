#include "meter_messages.hpp"

#include <stdexcept>
#include <string>

namespace duet::test {

std::vector<MeterMessage> take_meter_messages(Lv2TestHost& host) {
    const plugins::meter::BarMessageReader reader(
        [&host](const char* uri) { return host.map(uri); });
    std::vector<MeterMessage> messages;
    for (const Lv2TestHost::OutputAtom& output : host.take_output("notify")) {
        const LV2_Atom& atom = output.atom();
        std::string problem;
        const auto message =
            reader.read(static_cast<std::int64_t>(output.frame), atom.type,
                        output.bytes.data() + sizeof(LV2_Atom), atom.size, problem);
        if (!message)
            throw std::runtime_error("notify: " + problem);
        messages.push_back(*message);
    }
    return messages;
}

} // namespace duet::test
