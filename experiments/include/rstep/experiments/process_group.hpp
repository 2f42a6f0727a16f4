// The processes a campaign of walks runs on: this process alone, or, when the program was
// started by mpirun (and built with MPI, RSTEP_WITH_MPI), the ranks of MPI_COMM_WORLD. A
// campaign deals its items to the ranks, each rank runs its own on its threads, and exchange()
// gives every rank every item's record, so that all ranks hold the same result and rank 0
// writes the same files as one process would.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rstep/core/common/expected.hpp"

namespace rstep::experiments {

class ProcessGroup {
 public:
  /// Joins MPI_COMM_WORLD when the environment says mpirun started this process (OpenMPI's
  /// OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK, PMI's PMI_RANK) and the build has MPI; otherwise
  /// the group is this process alone. Call once from main(), before any thread starts.
  static void initialize(int* argc, char*** argv);
  /// Leaves MPI (if joined). Call once at the end of main().
  static void finalize();

  [[nodiscard]] static int rank();  ///< this process's rank, 0 alone
  [[nodiscard]] static int size();  ///< number of processes, 1 alone
  [[nodiscard]] static bool isRoot() { return rank() == 0; }
  /// Whether this build can join MPI (RSTEP_WITH_MPI).
  [[nodiscard]] static bool built();

  /// Collective: every rank passes the records of the items it ran (item index in [0, items),
  /// text); every rank receives all records by index ("" for an item no rank passed). Alone:
  /// the records themselves.
  [[nodiscard]] static std::vector<std::string> exchange(
      int items, const std::vector<std::pair<int, std::string>>& mine);
};

// Records of the items exchanged between ranks: text that reads back to the same values.

/// A double as exact text ("%a", hexadecimal), read back bit for bit by std::strtod.
std::string exactText(double value);
/// A record that carries an error instead of a result ('!' first).
std::string errorRecord(const Error& error);
/// The error of an error record; nothing for a result.
std::optional<Error> recordError(const std::string& record);
/// The fields of a record joined with `separator`, and split again (empty fields kept).
std::string joinFields(const std::vector<std::string>& fields, char separator = '\x1e');
std::vector<std::string> splitFields(const std::string& record, char separator = '\x1e');

}  // namespace rstep::experiments
