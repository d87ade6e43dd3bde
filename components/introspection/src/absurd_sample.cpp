#include "mav_introspection/absurd_sample.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace mav::introspection {

namespace {

/// ~100 years in nanoseconds: no clock of a flight is ever there.
constexpr std::int64_t kFarNs = 3'155'760'000'000'000'000LL;

bool is_stamp_name(std::string_view name) {
  const auto ends_with = [&](std::string_view s) {
    return name.size() >= s.size() && name.substr(name.size() - s.size()) == s;
  };
  return name == "sec" || name == "nanosec" || name == "stamp" || ends_with("t_ns") || ends_with("stamp_ns");
}

/// Writes the body little-endian, each primitive aligned to its size from the body's start
/// (as fastcdr's plain CDR and the decoder of this library read it).
class Writer {
 public:
  Writer(Absurdity a, std::mt19937_64& rng, const AbsurdSampleOptions& o) : a_(a), rng_(rng), o_(o) {
    out_ = {0x00, 0x01, 0x00, 0x00};
  }

  std::vector<std::uint8_t> take() { return std::move(out_); }

  void write_struct(const StructType& s, bool in_stamp) {
    if (s.base) write_struct(*s.base, in_stamp);
    // builtin_interfaces/Time and the like: every member of a struct named *Time is a stamp.
    const bool time_struct = s.name.size() >= 4 && s.name.substr(s.name.size() - 4) == "Time";
    for (const Member& m : s.members) {
      const bool stamp = in_stamp || time_struct || is_stamp_name(m.name);
      if (m.array_dims.empty()) {
        write(m.type, stamp, m.name);
      } else {
        std::uint64_t n = 1;
        for (auto d : m.array_dims) n *= d;
        for (std::uint64_t i = 0; i < n; ++i) write(m.type, stamp, m.name);
      }
    }
  }

 private:
  void write(const TypeSpec& t, bool stamp, std::string_view name) {
    switch (t.kind) {
      case TypeSpec::Kind::Primitive: return write_primitive(t.primitive, stamp);
      case TypeSpec::Kind::String: return write_string(t.bound, name);
      case TypeSpec::Kind::Enum: return put<std::uint32_t>(enum_value(*t.enum_type));
      case TypeSpec::Kind::Struct: return write_struct(*t.struct_type, stamp);
      case TypeSpec::Kind::Sequence: {
        std::uint32_t n = sequence_length(t.bound);
        put<std::uint32_t>(n);
        for (std::uint32_t i = 0; i < n; ++i) write(*t.element, stamp, name);
        return;
      }
      case TypeSpec::Kind::Named: break;
    }
    throw std::logic_error("absurd_sample: type '" + t.name + "' is unresolved: use types from a SchemaSet");
  }

  std::uint32_t sequence_length(std::uint32_t bound) {
    std::uint32_t max = o_.max_sequence_elements;
    if (bound != 0) max = std::min(max, bound);
    if (max == 0) return 0;
    // Wrong sizes include the empty sequence; the other classes send data to be read.
    const std::uint32_t min = a_ == Absurdity::kWrongSizes ? 0 : 1;
    return std::uniform_int_distribution<std::uint32_t>(min, max)(rng_);
  }

  void write_string(std::uint32_t bound, std::string_view name) {
    std::uint32_t max = std::min<std::uint32_t>(o_.max_sequence_elements, bound == 0 ? 1u << 20 : bound);
    std::string s;
    if (name == "vehicle_id" && !o_.vehicle_id.empty() && a_ != Absurdity::kHuge) {
      s = o_.vehicle_id;  // the right vehicle: the sample gets past that check to the others
    } else if (a_ == Absurdity::kHuge) {
      s.assign(max, 'x');
    } else {
      const std::uint32_t n = std::uniform_int_distribution<std::uint32_t>(0, std::min<std::uint32_t>(max, 16))(rng_);
      for (std::uint32_t i = 0; i < n; ++i) s += static_cast<char>(std::uniform_int_distribution<int>('a', 'z')(rng_));
    }
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }

  std::uint32_t enum_value(const EnumType& e) {
    if (a_ == Absurdity::kHuge || e.enumerators.empty()) return std::numeric_limits<std::uint32_t>::max();
    return e.enumerators[std::uniform_int_distribution<std::size_t>(0, e.enumerators.size() - 1)(rng_)].value;
  }

  void write_primitive(Primitive p, bool stamp) {
    switch (p) {
      case Primitive::Bool: return put<std::uint8_t>(static_cast<std::uint8_t>(rng_() & 1u));  // CDR allows 0 and 1 only
      case Primitive::Octet:
      case Primitive::UInt8: return put<std::uint8_t>(static_cast<std::uint8_t>(integer(0, 255, stamp)));
      case Primitive::Char:
      case Primitive::Int8: return put<std::int8_t>(static_cast<std::int8_t>(integer(-128, 127, stamp)));
      case Primitive::Int16: return put<std::int16_t>(static_cast<std::int16_t>(integer(-32768, 32767, stamp)));
      case Primitive::UInt16: return put<std::uint16_t>(static_cast<std::uint16_t>(integer(0, 65535, stamp)));
      case Primitive::Int32:
        return put<std::int32_t>(static_cast<std::int32_t>(integer(std::numeric_limits<std::int32_t>::min(),
                                                                   std::numeric_limits<std::int32_t>::max(), stamp)));
      case Primitive::UInt32:
        return put<std::uint32_t>(static_cast<std::uint32_t>(integer(0, std::numeric_limits<std::uint32_t>::max(), stamp)));
      case Primitive::Int64:
        if (stamp) return put<std::int64_t>(rng_() & 1u ? kFarNs : -kFarNs);
        return put<std::int64_t>(integer(std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(), false));
      case Primitive::UInt64:
        if (stamp) return put<std::uint64_t>(static_cast<std::uint64_t>(kFarNs));
        return put<std::uint64_t>(a_ == Absurdity::kHuge ? std::numeric_limits<std::uint64_t>::max()
                                                         : static_cast<std::uint64_t>(integer(0, 100000, false)));
      case Primitive::Float32: return put<float>(static_cast<float>(floating(3e38)));
      case Primitive::Float64: return put<double>(floating(1e300));
    }
  }

  /// An integer in [lo, hi] of the sample's class; stamps at the end of their range away from now.
  std::int64_t integer(std::int64_t lo, std::int64_t hi, bool stamp) {
    if (stamp) return rng_() & 1u ? hi : (lo < 0 ? lo : hi);
    switch (a_) {
      case Absurdity::kHuge: return rng_() & 1u || lo >= 0 ? hi : lo;
      case Absurdity::kWrongSizes: return std::uniform_int_distribution<std::int64_t>(std::max<std::int64_t>(lo, 0), std::min<std::int64_t>(hi, 100000))(rng_);
      case Absurdity::kNonFinite:
      case Absurdity::kFarStamps: return std::uniform_int_distribution<std::int64_t>(std::max<std::int64_t>(lo, 0), std::min<std::int64_t>(hi, 10))(rng_);
    }
    return 0;
  }

  double floating(double huge) {
    switch (a_) {
      case Absurdity::kNonFinite: {
        const double options[3] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity()};
        return options[rng_() % 3];
      }
      case Absurdity::kHuge: return rng_() & 1u ? huge : -huge;
      case Absurdity::kWrongSizes: return std::uniform_real_distribution<double>(-10.0, 10.0)(rng_);
      case Absurdity::kFarStamps: return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_);
    }
    return 0.0;
  }

  template <class T>
  void put(T v) {
    const std::size_t body = out_.size() - 4;
    out_.resize(out_.size() + (sizeof(T) - body % sizeof(T)) % sizeof(T), 0);
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // this machine is little endian, as the header says
    out_.insert(out_.end(), raw, raw + sizeof(T));
  }

  Absurdity a_;
  std::mt19937_64& rng_;
  const AbsurdSampleOptions& o_;
  std::vector<std::uint8_t> out_;
};

}  // namespace

std::string_view absurdity_name(Absurdity a) {
  switch (a) {
    case Absurdity::kNonFinite: return "non-finite";
    case Absurdity::kHuge: return "huge";
    case Absurdity::kWrongSizes: return "wrong sizes";
    case Absurdity::kFarStamps: return "far stamps";
  }
  return "?";
}

std::vector<std::uint8_t> absurd_sample(const StructType& type, Absurdity absurdity, std::mt19937_64& rng,
                                        const AbsurdSampleOptions& options) {
  static_assert(std::endian::native == std::endian::little, "absurd_sample writes little-endian CDR");
  Writer w(absurdity, rng, options);
  w.write_struct(type, false);
  return w.take();
}

std::vector<std::uint8_t> garbage_bytes(std::mt19937_64& rng, std::size_t max_bytes) {
  const std::size_t n = std::uniform_int_distribution<std::size_t>(4, std::max<std::size_t>(4, max_bytes))(rng);
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng());
  if (rng() & 1u) {
    out[0] = 0x00;  // a CDR header: the garbage reaches the type's deserializer
    out[1] = static_cast<std::uint8_t>(rng() & 1u);
  }
  return out;
}

}  // namespace mav::introspection
