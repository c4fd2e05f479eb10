#pragma once
// The rate of failed AUTHs, per client address and overall (no I/O, no allocation). Each is a
// token bucket: a burst of failures, then a steady rate. While either bucket is empty an AUTH is
// refused without looking at the token, so that guessing costs time however many connections
// an attacker opens. An IPv6 client is known by its /64, which one host can fill with addresses.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

namespace usv_fusiond {

struct AuthLimits {
  double per_address_burst = 5.0;
  double per_address_per_s = 0.1;  // a failure every 10 s, after the burst
  double global_burst = 30.0;
  double global_per_s = 1.0;
};

/// A client address as 16 bytes (IPv4 as IPv4-mapped IPv6).
using AddressKey = std::array<std::uint8_t, 16>;

class AuthLimiter {
 public:
  static constexpr std::size_t kTrackedAddresses = 256;  // the least recently failed is forgotten first
  static constexpr std::size_t kIpv6PrefixBytes = 8;     // a /64

  explicit AuthLimiter(AuthLimits limits = {}) : lim_(limits) { global_.tokens = lim_.global_burst; }

  /// The key of an address given as 16 bytes: an IPv6 address outside ::ffff:0:0/96 by its /64.
  static AddressKey key(const AddressKey& v6) {
    static constexpr std::uint8_t kMapped[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xFF, 0xFF};
    if (std::memcmp(v6.data(), kMapped, sizeof kMapped) == 0) return v6;
    AddressKey k{};
    std::copy_n(v6.begin(), kIpv6PrefixBytes, k.begin());
    return k;
  }

  /// Whether an AUTH from this address may be looked at now.
  bool allowed(const AddressKey& a, std::int64_t now_ns) {
    refill(global_, lim_.global_burst, lim_.global_per_s, now_ns);
    if (global_.tokens < 1.0) return false;
    const Entry* e = find(key(a));
    if (!e) return true;
    Bucket b = e->bucket;
    refill(b, lim_.per_address_burst, lim_.per_address_per_s, now_ns);
    return b.tokens >= 1.0;
  }

  /// Counts a failed AUTH from this address.
  void failed(const AddressKey& a, std::int64_t now_ns) {
    refill(global_, lim_.global_burst, lim_.global_per_s, now_ns);
    global_.tokens = std::max(0.0, global_.tokens - 1.0);
    const AddressKey k = key(a);
    Entry* e = find(k);
    if (!e) {
      e = &table_[0];
      for (auto& t : table_) {
        if (!t.used) {
          e = &t;
          break;
        }
        if (t.bucket.t_ns < e->bucket.t_ns) e = &t;
      }
      *e = Entry{};
      e->used = true;
      e->address = k;
      e->bucket.tokens = lim_.per_address_burst;
      e->bucket.t_ns = now_ns;
    }
    refill(e->bucket, lim_.per_address_burst, lim_.per_address_per_s, now_ns);
    e->bucket.tokens = std::max(0.0, e->bucket.tokens - 1.0);
  }

 private:
  struct Bucket {
    double tokens = 0.0;
    std::int64_t t_ns = 0;
  };
  struct Entry {
    bool used = false;
    AddressKey address{};
    Bucket bucket;
  };

  static void refill(Bucket& b, double burst, double per_s, std::int64_t now_ns) {
    constexpr double kNsPerS = 1e9;
    if (now_ns > b.t_ns) b.tokens = std::min(burst, b.tokens + static_cast<double>(now_ns - b.t_ns) / kNsPerS * per_s);
    b.t_ns = std::max(b.t_ns, now_ns);
  }

  Entry* find(const AddressKey& k) {
    for (auto& t : table_)
      if (t.used && t.address == k) return &t;
    return nullptr;
  }

  AuthLimits lim_;
  Bucket global_;
  std::array<Entry, kTrackedAddresses> table_{};
};

}  // namespace usv_fusiond
