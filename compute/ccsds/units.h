// compute/ccsds/units.h: the units written in CDM brackets ("[km]", "[m**2/s]", "[%]") and their
// conversion to SI.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace apsis::compute {

// A unit as a power product of length, time and mass with a factor to SI:
// value_si = value * to_si. Percent is dimensionless with to_si = 0.01.
struct Unit {
  int length = 0, time = 0, mass = 0;
  double to_si = 1.0;

  bool same_dimension(const Unit& o) const {
    return length == o.length && time == o.time && mass == o.mass;
  }
  // A readable name of the dimension ("length", "velocity", "length^2/time", ...).
  std::string dimension_name() const;
};

// Parses the CCSDS unit syntax: names m, km, s, sec, min, h, d, kg, g, W and %, joined by * and
// /, powers with **, parentheses (e.g. "m**3/(kg*s)"). Returns nullopt with `why` set when the
// text is not a unit.
std::optional<Unit> parse_unit(std::string_view text, std::string* why = nullptr);

}  // namespace apsis::compute
