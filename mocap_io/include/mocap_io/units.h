// Length units as files state them.
#pragma once

#include <optional>
#include <string>

namespace mocap {

// Millimetres in one of `units`: "mm" 1, "cm" 10, "dm" 100, "m" / "meter(s)" / "metre(s)" and
// their truncations ("mete") 1000, "in" / "inch(es)" 25.4, "ft" 304.8; case and surrounding
// blanks ignored. nullopt for anything else.
std::optional<double> MillimetresPerUnit(const std::string& units);

// Scales a 3-D recording's samples from its file units to millimetres and records the factor.
// Unknown units are left as they are (the caller warns); returns whether the units were known.
struct MarkerRecording;
bool NormaliseToMillimetres(MarkerRecording& recording);

}  // namespace mocap
