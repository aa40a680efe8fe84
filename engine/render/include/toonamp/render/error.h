#pragma once
// The one exception type of toonamp::render: its message says what failed and where.

#include <stdexcept>

namespace toonamp::render {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace toonamp::render
