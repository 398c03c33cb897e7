#include "geo/utc_time.hpp"

#include "geo/error.hpp"

#include <chrono>
#include <cstdio>

namespace macchia::geo {

namespace {
bool digits(const std::string& s, std::size_t at, std::size_t n, int& out) {
  if (at + n > s.size()) return false;
  out = 0;
  for (std::size_t i = at; i < at + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    out = out * 10 + (s[i] - '0');
  }
  return true;
}

std::optional<std::int64_t> civil(int y, int mo, int d, int h, int mi, int sec) {
  using namespace std::chrono;
  const year_month_day ymd{year{y}, month{unsigned(mo)}, day{unsigned(d)}};
  if (y < 1900 || y > 2200 || !ymd.ok() || h > 23 || mi > 59 || sec > 60) return std::nullopt;
  return std::int64_t(sys_days{ymd}.time_since_epoch().count()) * 86400 + h * 3600 + mi * 60 + sec;
}

// "+HH:MM", "-HH:MM", "+HHMM" or "Z" at s[at..]: seconds east of UTC.
std::optional<int> zone(const std::string& s, std::size_t at) {
  if (at + 1 == s.size() && (s[at] == 'Z' || s[at] == 'z')) return 0;
  if (at >= s.size() || (s[at] != '+' && s[at] != '-')) return std::nullopt;
  int h = 0, m = 0;
  const std::size_t rest = s.size() - at - 1;
  if (!digits(s, at + 1, 2, h)) return std::nullopt;
  if (rest == 5 && s[at + 3] == ':' && digits(s, at + 4, 2, m)) {
  } else if (rest == 4 && digits(s, at + 3, 2, m)) {
  } else {
    return std::nullopt;
  }
  if (h > 14 || m > 59) return std::nullopt;
  return (s[at] == '-' ? -1 : 1) * (h * 3600 + m * 60);
}
} // namespace

std::string UtcTime::iso() const {
  using namespace std::chrono;
  const sys_seconds t{seconds{unixSeconds}};
  const sys_days day = floor<days>(t);
  const year_month_day ymd{day};
  const auto s = (t - day).count();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02d:%02d:%02dZ", int(ymd.year()),
                unsigned(ymd.month()), unsigned(ymd.day()), int(s / 3600), int(s / 60 % 60),
                int(s % 60));
  return buf;
}

UtcTime parseIsoTime(const std::string& s, const std::string& what) {
  auto bad = [&](const std::string& why) -> InputError {
    return InputError(what + ": \"" + s.substr(0, 64) + "\" " + why +
                      "; expected ISO 8601 with a zone, e.g. 2020-06-05T08:12:00Z or "
                      "2020-06-05T10:12+02:00");
  };
  int y, mo, d, h, mi, sec = 0;
  if (s.size() > 64 || !digits(s, 0, 4, y) || s.size() < 16 || s[4] != '-' ||
      !digits(s, 5, 2, mo) || s[7] != '-' || !digits(s, 8, 2, d) ||
      (s[10] != 'T' && s[10] != 't' && s[10] != ' ') || !digits(s, 11, 2, h) || s[13] != ':' ||
      !digits(s, 14, 2, mi))
    throw bad("is not a date and time");
  std::size_t at = 16;
  if (at < s.size() && s[at] == ':') {
    if (!digits(s, at + 1, 2, sec)) throw bad("has no seconds after the second ':'");
    at += 3;
    if (at < s.size() && s[at] == '.') { // fractions of a second: the sun moves 0.004° a second
      ++at;
      while (at < s.size() && s[at] >= '0' && s[at] <= '9')
        ++at;
    }
  }
  const auto local = civil(y, mo, d, h, mi, sec);
  if (!local) throw bad("is not a valid date and time in years 1900..2200");
  if (at == s.size()) throw bad("has no time zone (Z or +HH:MM)");
  const auto east = zone(s, at);
  if (!east) throw bad("has a time zone that is not Z or +HH:MM");
  return {*local - *east};
}

std::optional<UtcTime> exifTime(const std::string& dt, const std::string& offset) {
  int y, mo, d, h, mi, sec;
  if (dt.size() < 19 || !digits(dt, 0, 4, y) || dt[4] != ':' || !digits(dt, 5, 2, mo) ||
      dt[7] != ':' || !digits(dt, 8, 2, d) || dt[10] != ' ' || !digits(dt, 11, 2, h) ||
      dt[13] != ':' || !digits(dt, 14, 2, mi) || dt[16] != ':' || !digits(dt, 17, 2, sec))
    return std::nullopt;
  const auto local = civil(y, mo, d, h, mi, sec);
  const auto east = offset.empty() ? std::nullopt : zone(offset, 0);
  if (!local || !east) return std::nullopt;
  return UtcTime{*local - *east};
}

} // namespace macchia::geo
