#pragma once
// A systematic Reed-Solomon erasure code over GF(2^8): k data shards and m parity shards of
// equal size; any k of the n = k + m shards give back the data.
//
// The generator is [I_k; C] with C the m x k Cauchy matrix C[i][j] = 1 / (x_i + y_j),
// x_i = k + i, y_j = j (all x_i, y_j distinct, so x_i + y_j = x_i ^ y_j != 0). Every square
// submatrix of a Cauchy matrix is invertible, hence so is every k x k row selection of
// [I_k; C] (expanding along its identity rows leaves a square Cauchy minor): that is the
// "any k of n" property. n <= 255 keeps the x_i, y_j distinct elements of the field.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mav::link_fec {

/// One received shard for decode(): its index in [0, n) and its shard_bytes bytes.
struct ShardView {
  std::size_t index = 0;
  const std::uint8_t* data = nullptr;
};

class ErasureCode {
 public:
  /// k >= 1, m >= 0, k + m <= 255; otherwise std::invalid_argument naming the values.
  ErasureCode(std::size_t data_shards, std::size_t parity_shards);

  std::size_t data_shards() const { return k_; }
  std::size_t parity_shards() const { return m_; }
  std::size_t total_shards() const { return k_ + m_; }
  /// Row i (< m) of the parity matrix C, k coefficients.
  const std::uint8_t* parity_row(std::size_t i) const { return &parity_matrix_[i * k_]; }

  /// parity[i] = sum_j C[i][j] * data[j], each buffer shard_bytes long. data must hold k
  /// pointers and parity m (else std::invalid_argument); parity must not overlap data.
  void encode(const std::vector<const std::uint8_t*>& data, std::size_t shard_bytes,
              std::vector<std::uint8_t*>& parity) const;

  /// Writes all k data shards to data_out (k pointers, shard_bytes each) from the first k
  /// distinct valid shards of `present` (index < n, non-null data; duplicates and bad entries
  /// are skipped, data shards preferred since they need no arithmetic). Returns false, leaving
  /// data_out unspecified, when fewer than k distinct valid shards are present or data_out is
  /// not k non-null pointers. data_out[j] may be the very buffer of present data shard j;
  /// otherwise outputs must not overlap inputs.
  bool decode(const std::vector<ShardView>& present, std::size_t shard_bytes,
              const std::vector<std::uint8_t*>& data_out) const;

 private:
  std::size_t k_;
  std::size_t m_;
  std::vector<std::uint8_t> parity_matrix_;  ///< m x k, row major
};

/// Inverts the n x n matrix `a` (row major) over GF(2^8) in place by Gauss-Jordan elimination;
/// false (a unspecified) when it is singular.
bool invert_matrix(std::vector<std::uint8_t>& a, std::size_t n);

}  // namespace mav::link_fec
