#pragma once
/// \file
/// Point marker shapes shared by charts and map views.

namespace auf::render {

enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross };

}  // namespace auf::render
