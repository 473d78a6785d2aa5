// roam_demonstrations/demonstrations.hpp — recorded motions (demonstrations) in, for learning a model.
//
// Sources:
//  * MAT-files (`load_mat`), either layout, told apart by their variables:
//  * LASA handwriting .mat files (MATLAB v5, zlib-compressed), read through libmatio by variable
//    NAME (the variable order differs between files): `demos` is a 1×N cell array of 1×1 structs
//    with fields `pos` (2×n double), `t` (1×n) and `vel` (2×n); other variables and fields
//    (`dt`, `acc`) are ignored. The dataset's own `vel` is used, not recomputed.
//  * ds-opt .mat files (robot demonstrations, e.g. kinesthetic teaching of a KUKA arm): `data` is
//    an N×1 or 1×N cell array, each cell a 2D×T double matrix whose first D rows are the position
//    and the next D rows the velocity (D = 2 or 3, the same in every cell); an optional `dt`
//    (1×1, seconds per sample; 0.01 s when absent) gives the times t = k·dt.
//  * CSV: header `demo,t,x,y[,z]` or `demo,t,x,y[,z],vx,vy[,vz]`, one sample per row, a demo's
//    rows contiguous and t strictly increasing within it. Without velocity columns the
//    velocities are forward differences and the last sample's velocity is zero, as in LASA.
//    Trailing blank lines, CR line ends and a UTF-8 BOM are tolerated, as in csv_io.hpp.
//
// Subsampling keeps samples 0, s, 2s, … of every demo (positions, velocities and times alike,
// velocities computed before subsampling). It starts at the first sample, so the last one — in
// LASA the target (0, 0) — is kept only when (n − 1) is a multiple of s.
//
// Every error is an InputError naming the file and the place, e.g.
//   Angle.mat: demos{3}.pos: expected a 2×N double matrix, got 3×1000
//   Angle.mat: demos{2}.vel(1,17): not finite (nan)
//   3D_sink.mat: data{3}: expected a 4×T or 6×T double matrix, got 5×700 double
//   walk.csv:12: t must increase within demo 2 (0.5 after 0.5 on line 11)
// MATLAB-side indices (demos{i}, (row,column)) are 1-based like MATLAB's own.
#ifndef ROAM_DEMONSTRATIONS_DEMONSTRATIONS_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_DEMONSTRATIONS_HPP_INCLUDED

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace roam_host {

/// One demonstration: samples in time order, positions and velocities row-major [n][dim].
struct Demonstration {
  std::vector<double> t;
  std::vector<double> position;
  std::vector<double> velocity;
  /// Where the demonstration ends, before any subsampling (its target): subsampling may drop
  /// the last sample, the learner's attractor must not move with it.
  std::vector<double> end_position;
  std::size_t size() const { return t.size(); }
};

struct DemonstrationSet {
  int dimension = 2;
  std::vector<Demonstration> demos;
  std::string source;  // the file read, for messages and the model file
  /// What align_end_points added to each demonstration's positions ([demos][dim]); empty when
  /// the demonstrations already ended at one point (no shift).
  std::vector<double> end_shift;

  /// FNV-1a 64 of the data, the "data hash" of a model. Bytes hashed, every integer as a
  /// little-endian uint64 and every double as the little-endian bytes of its IEEE-754 bits:
  /// dimension, number of demos, then per demo: its sample count n, t[0..n),
  /// position[0..n·dim), velocity[0..n·dim). `source` is not hashed (a moved file keeps its
  /// hash); the result is the same on every host.
  std::uint64_t hash() const;
};

/// LASA handwriting .mat (MATLAB v5, zlib-compressed; read through libmatio, variables by NAME).
/// `demos` are 1-based indices (empty = all 7 in order; no duplicates), loaded in the order
/// given; every `subsample`-th sample is kept (positions AND the dataset's own `vel`, both
/// subsampled, starting at the first sample). `dimension` is 2.
DemonstrationSet load_lasa(const std::string& path, const std::vector<int>& demos, int subsample);

/// ds-opt .mat (see the top of this file): `demos` and `subsample` as for load_lasa; the
/// demonstrations' own velocity rows are used. `dimension` is 2 or 3. No end point alignment.
DemonstrationSet load_ds_opt(const std::string& path, const std::vector<int>& demos, int subsample);

/// A MAT-file of either layout: `demos` (a struct array) → load_lasa, else `data` (a cell
/// array) → load_ds_opt; then align_end_points. InputError naming the file's variables when it
/// holds neither.
DemonstrationSet load_mat(const std::string& path, const std::vector<int>& demos, int subsample);

/// ds-opt's handling of demonstrations that end at different points: the attractor is the mean
/// of the end points (end_position), and each demonstration is shifted by a constant so that it
/// ends there (positions and end_position; velocities and times unchanged). The shifts go to
/// `end_shift`. When all end points are already equal nothing changes and end_shift stays empty
/// (so LASA data and its model bytes are untouched).
void align_end_points(DemonstrationSet& set);
/// The same, to a given `target` (size = dimension) instead of the set's own mean: e.g. a
/// benchmark's test demonstrations moved to the end point the model was trained toward.
void align_end_points(DemonstrationSet& set, const std::vector<double>& target);

/// The length of the largest shift in `end_shift` (0 when empty), in the data's units.
double largest_end_shift(const DemonstrationSet& set);

/// CSV demonstrations (see the top of this file), in the order of their first rows.
/// `subsample` as above (applied after the velocities are computed).
DemonstrationSet load_demonstration_csv(const std::string& path, int subsample);
/// Same, from a stream; `source` names it in messages and in the result.
DemonstrationSet parse_demonstration_csv(std::istream& in, const std::string& source,
                                         int subsample);

/// Writes `set` as CSV demonstrations, atomically (roam_schema/atomic_file.hpp): the header
/// `demo,t,x,y[,z]`, demo ids 1, 2, … in order, numbers as %.17g (they read back exactly);
/// positions only — load_demonstration_csv derives the velocities (forward differences).
/// InputError when a demo is not of the set's dimension or has fewer than 2 samples.
void write_demonstration_csv(const std::string& path, const DemonstrationSet& set);

/// Parses "1,2,3,4" (1-based, no duplicates) for --demos; errors name the option.
std::vector<int> parse_demo_list(const std::string& text);

}  // namespace roam_host

#endif  // ROAM_DEMONSTRATIONS_DEMONSTRATIONS_HPP_INCLUDED
