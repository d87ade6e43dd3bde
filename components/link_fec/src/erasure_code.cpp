#include "mav_link_fec/erasure_code.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "mav_link_fec/gf256.hpp"

namespace mav::link_fec {

ErasureCode::ErasureCode(std::size_t data_shards, std::size_t parity_shards)
    : k_(data_shards), m_(parity_shards) {
  if (k_ < 1 || k_ + m_ > 255 || m_ > 255)
    throw std::invalid_argument("ErasureCode: need data_shards >= 1, parity_shards >= 0 and data_shards + parity_shards "
                                "<= 255, got data_shards " + std::to_string(k_) + ", parity_shards " +
                                std::to_string(m_));
  parity_matrix_.resize(m_ * k_);
  for (std::size_t i = 0; i < m_; ++i)
    for (std::size_t j = 0; j < k_; ++j)
      parity_matrix_[i * k_ + j] = gf256::inv(static_cast<std::uint8_t>((k_ + i) ^ j));
}

void ErasureCode::encode(const std::vector<const std::uint8_t*>& data, std::size_t shard_bytes,
                         std::vector<std::uint8_t*>& parity) const {
  if (data.size() != k_ || parity.size() != m_)
    throw std::invalid_argument("ErasureCode::encode: expected " + std::to_string(k_) + " data and " +
                                std::to_string(m_) + " parity buffers, got " + std::to_string(data.size()) +
                                " and " + std::to_string(parity.size()));
  if (shard_bytes == 0) return;
  for (std::size_t j = 0; j < k_; ++j)
    if (data[j] == nullptr) throw std::invalid_argument("ErasureCode::encode: data buffer " + std::to_string(j) + " is null");
  for (std::size_t i = 0; i < m_; ++i) {
    if (parity[i] == nullptr) throw std::invalid_argument("ErasureCode::encode: parity buffer " + std::to_string(i) + " is null");
    const std::uint8_t* row = parity_row(i);
    gf256::mul_region(parity[i], data[0], row[0], shard_bytes);
    for (std::size_t j = 1; j < k_; ++j) gf256::mul_add_region(parity[i], data[j], row[j], shard_bytes);
  }
}

bool ErasureCode::decode(const std::vector<ShardView>& present, std::size_t shard_bytes,
                         const std::vector<std::uint8_t*>& data_out) const {
  if (data_out.size() != k_) return false;
  for (const std::uint8_t* p : data_out)
    if (p == nullptr) return false;
  const std::size_t n = k_ + m_;

  // Pick k distinct shards: every data shard that arrived, then parity to fill the gaps.
  std::vector<const std::uint8_t*> by_index(n, nullptr);
  for (const ShardView& s : present)
    if (s.index < n && s.data != nullptr && by_index[s.index] == nullptr) by_index[s.index] = s.data;
  std::vector<std::size_t> chosen;
  chosen.reserve(k_);
  for (std::size_t i = 0; i < n && chosen.size() < k_; ++i)
    if (by_index[i] != nullptr) chosen.push_back(i);
  if (chosen.size() < k_) return false;

  std::vector<std::size_t> missing;
  for (std::size_t j = 0; j < k_; ++j)
    if (by_index[j] == nullptr) missing.push_back(j);

  if (!missing.empty() && shard_bytes > 0) {
    // Rows of [I; C] of the chosen shards: chosen * data = received, so data = inverse * received.
    std::vector<std::uint8_t> a(k_ * k_, 0);
    for (std::size_t r = 0; r < k_; ++r) {
      const std::size_t i = chosen[r];
      if (i < k_)
        a[r * k_ + i] = 1;
      else
        std::memcpy(&a[r * k_], parity_row(i - k_), k_);
    }
    if (!invert_matrix(a, k_)) return false;  // cannot happen for a Cauchy code; kept as a guard
    for (std::size_t j : missing) {
      const std::uint8_t* row = &a[j * k_];
      gf256::mul_region(data_out[j], by_index[chosen[0]], row[0], shard_bytes);
      for (std::size_t r = 1; r < k_; ++r) gf256::mul_add_region(data_out[j], by_index[chosen[r]], row[r], shard_bytes);
    }
  }
  // Copied after the reconstruction, which reads these shards in place.
  for (std::size_t j = 0; j < k_; ++j)
    if (by_index[j] != nullptr && by_index[j] != data_out[j] && shard_bytes > 0)
      std::memmove(data_out[j], by_index[j], shard_bytes);
  return true;
}

bool invert_matrix(std::vector<std::uint8_t>& a, std::size_t n) {
  if (a.size() != n * n) return false;
  std::vector<std::uint8_t> b(n * n, 0);
  for (std::size_t i = 0; i < n; ++i) b[i * n + i] = 1;
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    while (pivot < n && a[pivot * n + col] == 0) ++pivot;
    if (pivot == n) return false;
    if (pivot != col)
      for (std::size_t c = 0; c < n; ++c) {
        std::swap(a[pivot * n + c], a[col * n + c]);
        std::swap(b[pivot * n + c], b[col * n + c]);
      }
    const std::uint8_t scale = gf256::inv(a[col * n + col]);
    gf256::mul_region(&a[col * n], &a[col * n], scale, n);
    gf256::mul_region(&b[col * n], &b[col * n], scale, n);
    for (std::size_t r = 0; r < n; ++r) {
      const std::uint8_t f = a[r * n + col];
      if (r == col || f == 0) continue;
      gf256::mul_add_region(&a[r * n], &a[col * n], f, n);
      gf256::mul_add_region(&b[r * n], &b[col * n], f, n);
    }
  }
  a.swap(b);
  return true;
}

}  // namespace mav::link_fec
