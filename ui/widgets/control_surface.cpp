#include "widgets/control_surface.hpp"

#include <cmath>
#include <limits>

namespace duet::ui {

std::string ControlPort::label_of(float value) const {
    const ControlScalePoint* nearest = nullptr;
    float distance = std::numeric_limits<float>::infinity();
    for (const ControlScalePoint& point : scale_points) {
        const float d = std::fabs(point.value - value);
        if (d < distance) {
            distance = d;
            nearest = &point;
        }
    }
    // Half a step: the scale points of an integer port are whole numbers.
    if (nearest == nullptr || !(distance < 0.5f))
        return {};
    return nearest->label;
}

const std::vector<ControlParameter>& ControlSurface::parameters() const {
    static const std::vector<ControlParameter> none;
    return none;
}

const ControlPort* ControlSurface::find(std::string_view symbol) const {
    for (const ControlPort& port : ports())
        if (port.symbol == symbol)
            return &port;
    return nullptr;
}

} // namespace duet::ui
