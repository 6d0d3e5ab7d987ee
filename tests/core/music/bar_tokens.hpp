#pragma once
// A bar of sixteenth tokens written out by hand, for the tokenizer's and the template's tests.

#include "music/tokenizer.hpp"

#include <algorithm>
#include <initializer_list>

namespace duet::music::test {

/// The bar whose first sixteenths are `values` and the rest rests (token 0).
inline BarTokens tokens(std::initializer_list<int> values) {
    BarTokens bar{};
    std::copy(values.begin(), values.end(), bar.begin());
    return bar;
}

} // namespace duet::music::test
