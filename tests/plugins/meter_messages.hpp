#pragma once

#include "bar_message_reader.hpp"
#include "lv2_test_host.hpp"

#include <vector>

namespace duet::test {

/// One object the meter sent on `notify`, decoded by the host's reader.
using MeterMessage = plugins::meter::BarMessage;
using plugins::meter::latest_per_bar;

/// Decodes the atoms the meter's notify port wrote since the last call. Throws
/// std::runtime_error for an atom that is not a meter:Reset or meter:Bar object, or a bar object
/// with an unknown property or a property of the wrong type.
std::vector<MeterMessage> take_meter_messages(Lv2TestHost& host);

} // namespace duet::test
