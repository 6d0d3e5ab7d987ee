// The LV2 C interface of the Duet Robot.
#include "common/lv2_adapter.hpp"
#include "robot_output.hpp"
#include "robot_uris.hpp"

#include <exception>
#include <string_view>

#include <lv2/log/log.h>
#include <lv2/log/logger.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::robot {
namespace {

static_assert(std::string_view(DUET_LV2_URI) == uris::plugin,
              "the build's plugin URI and robot_uris.hpp disagree");

RobotOutput* create(double sample_rate, const char* bundle_path,
                    const LV2_Feature* const* features) {
    const LV2_URID_Map* map = nullptr;
    LV2_Log_Log* log = nullptr;
    if (!query_map_and_log(features, map, log) || bundle_path == nullptr)
        return nullptr;
    try {
        return new RobotOutput(sample_rate, bundle_path, *map, log);
    } catch (const std::exception& e) {
        LV2_Log_Logger logger;
        lv2_log_logger_init(&logger, const_cast<LV2_URID_Map*>(map), log);
        lv2_log_error(&logger, "Duet Robot: cannot start: %s\n", e.what());
        return nullptr;
    }
}

constexpr LV2_Descriptor descriptor = Lv2Adapter<RobotOutput, create>::descriptor(uris::plugin);

} // namespace
} // namespace duet::plugins::robot

LV2_SYMBOL_EXPORT const LV2_Descriptor* lv2_descriptor(std::uint32_t index) {
    return index == 0 ? &duet::plugins::robot::descriptor : nullptr;
}
