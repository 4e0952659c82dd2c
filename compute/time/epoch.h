// compute/time/epoch.h: UTC epochs as CDMs write them (calendar and day-of-year forms).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace apsis::compute {

// A UTC instant kept as whole seconds since 2000-01-01T00:00:00 UTC plus a fraction in [0, 1).
// Leap seconds are not counted (as in POSIX time): differences across a leap second are off
// by one second, which no conjunction quantity apsis computes is sensitive to.
struct Epoch {
  int64_t seconds = 0;    // whole seconds since 2000-01-01T00:00:00 UTC [s]
  double fraction = 0.0;  // [0, 1) [s]

  // Seconds from `other` to this epoch [s].
  double seconds_since(const Epoch& other) const;
  // This epoch moved by dt [s].
  Epoch plus(double dt) const;
  // Julian date (UTC) [d]; loses sub-microsecond precision.
  double julian_date() const;
  // ISO calendar form with `decimals` digits of fraction (0..9), e.g. 2010-03-13T22:37:52.618.
  std::string iso(int decimals = 3) const;
  // Unix time [s] (for PDF dates and SOURCE_DATE_EPOCH).
  int64_t unix_seconds() const;

  bool operator==(const Epoch&) const = default;
  bool operator<(const Epoch& o) const {
    return seconds < o.seconds || (seconds == o.seconds && fraction < o.fraction);
  }
};

// Calendar fields of an epoch (UTC).
struct CalendarTime {
  int year = 2000, month = 1, day = 1, hour = 0, minute = 0;
  double second = 0;  // [s], may be in [60, 61) on a leap second
};

// Parses "YYYY-MM-DDThh:mm:ss[.f...]" or "YYYY-DDDThh:mm:ss[.f...]" (CCSDS 502/508 forms);
// a trailing "Z" is tolerated. Returns nullopt with `why` set when the text is not a valid date
// (for instance 2010-04-31 or day 366 of a common year).
std::optional<Epoch> parse_epoch(std::string_view text, std::string* why = nullptr);

Epoch epoch_from_calendar(const CalendarTime& c);
CalendarTime calendar_from_epoch(const Epoch& e);
Epoch epoch_from_unix(int64_t unix_seconds);

// SOURCE_DATE_EPOCH when it is set to an integer (Unix seconds, as reproducible-builds.org
// defines it) [s]: the one date the outputs may take instead of their input's.
std::optional<int64_t> source_date_epoch();

}  // namespace apsis::compute
