// The headers the tests' precompiled header holds (tests/CMakeLists.txt): those most test sources
// include, and the heaviest to parse. A test target without Eigen's include path parses the rest.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#if __has_include(<Eigen/Dense>)
#include <Eigen/Dense>
#endif
