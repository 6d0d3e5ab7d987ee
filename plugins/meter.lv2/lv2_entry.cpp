// The LV2 C interface of the Duet Meter.
#include "common/lv2_adapter.hpp"
#include "meter.hpp"
#include "meter_uris.hpp"

#include <string_view>

#include <lv2/urid/urid.h>
#include <lv2/worker/worker.h>

namespace duet::plugins::meter {
namespace {

static_assert(std::string_view(DUET_LV2_URI) == uris::plugin,
              "the build's plugin URI and meter_uris.hpp disagree");

Meter* create(double sample_rate, const char*, const LV2_Feature* const* features) {
    const LV2_URID_Map* map = nullptr;
    const LV2_Worker_Schedule* schedule = nullptr;
    const char* missing = lv2_features_query(features, LV2_URID__map, &map, true,
                                             LV2_WORKER__schedule, &schedule, false, nullptr);
    if (missing != nullptr)
        return nullptr;
    return new Meter(sample_rate, *map, schedule);
}

constexpr LV2_Descriptor descriptor = Lv2Adapter<Meter, create>::descriptor(uris::plugin);

} // namespace
} // namespace duet::plugins::meter

LV2_SYMBOL_EXPORT const LV2_Descriptor* lv2_descriptor(std::uint32_t index) {
    return index == 0 ? &duet::plugins::meter::descriptor : nullptr;
}
