// The LV2 C interface of the Duet Accompanist.
#include "accompanist.hpp"
#include "accompanist_uris.hpp"
#include "common/lv2_adapter.hpp"

#include <string_view>

#include <lv2/log/log.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::accompanist {
namespace {

static_assert(std::string_view(DUET_LV2_URI) == uris::plugin,
              "the build's plugin URI and accompanist_uris.hpp disagree");

Accompanist* create(double sample_rate, const char* bundle_path,
                    const LV2_Feature* const* features) {
    const LV2_URID_Map* map = nullptr;
    LV2_Log_Log* log = nullptr;
    if (!query_map_and_log(features, map, log) || bundle_path == nullptr)
        return nullptr;
    return new Accompanist(sample_rate, bundle_path, *map, log);
}

constexpr LV2_Descriptor descriptor = Lv2Adapter<Accompanist, create>::descriptor(uris::plugin);

} // namespace
} // namespace duet::plugins::accompanist

LV2_SYMBOL_EXPORT const LV2_Descriptor* lv2_descriptor(std::uint32_t index) {
    return index == 0 ? &duet::plugins::accompanist::descriptor : nullptr;
}
