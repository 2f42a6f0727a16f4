// The processes of a campaign (process_group.hpp): MPI when built with it and started by
// mpirun, this process alone otherwise.
#include "rstep/experiments/process_group.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#ifdef RSTEP_HAVE_MPI
#include <mpi.h>
#endif

namespace rstep::experiments {
namespace {

int g_rank = 0;
int g_size = 1;
bool g_joined = false;

// Records as bytes: per record its index (int64), its length (int64) and its text.
std::string pack(const std::vector<std::pair<int, std::string>>& records) {
  std::string bytes;
  for (const auto& [index, text] : records) {
    const std::int64_t header[2] = {index, static_cast<std::int64_t>(text.size())};
    bytes.append(reinterpret_cast<const char*>(header), sizeof header);
    bytes += text;
  }
  return bytes;
}

void unpack(const char* data, std::size_t size, std::vector<std::string>& out) {
  std::size_t at = 0;
  while (at + 2 * sizeof(std::int64_t) <= size) {
    std::int64_t header[2];
    std::memcpy(header, data + at, sizeof header);
    at += sizeof header;
    const auto length = static_cast<std::size_t>(header[1]);
    if (header[0] >= 0 && static_cast<std::size_t>(header[0]) < out.size()) {
      out[static_cast<std::size_t>(header[0])].assign(data + at, length);
    }
    at += length;
  }
}

bool startedByMpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

}  // namespace

bool ProcessGroup::built() {
#ifdef RSTEP_HAVE_MPI
  return true;
#else
  return false;
#endif
}

void ProcessGroup::initialize(int* argc, char*** argv) {
#ifdef RSTEP_HAVE_MPI
  if (g_joined || !startedByMpirun()) return;
  MPI_Init(argc, argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_joined = true;
#else
  (void)argc;
  (void)argv;
  (void)startedByMpirun;
#endif
}

void ProcessGroup::finalize() {
#ifdef RSTEP_HAVE_MPI
  if (g_joined) MPI_Finalize();
#endif
  g_joined = false;
  g_rank = 0;
  g_size = 1;
}

int ProcessGroup::rank() { return g_rank; }
int ProcessGroup::size() { return g_size; }

std::vector<std::string> ProcessGroup::exchange(
    int items, const std::vector<std::pair<int, std::string>>& mine) {
  std::vector<std::string> all(static_cast<std::size_t>(items > 0 ? items : 0));
  const std::string bytes = pack(mine);
#ifdef RSTEP_HAVE_MPI
  if (g_joined && g_size > 1) {
    // Every rank's byte count, then every rank's bytes (counts fit an int: records are short).
    const int count = static_cast<int>(bytes.size());
    std::vector<int> counts(static_cast<std::size_t>(g_size));
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::vector<int> offsets(static_cast<std::size_t>(g_size), 0);
    std::size_t total = 0;
    for (int r = 0; r < g_size; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += static_cast<std::size_t>(counts[static_cast<std::size_t>(r)]);
    }
    std::string received(total, '\0');
    MPI_Allgatherv(bytes.data(), count, MPI_CHAR, received.data(), counts.data(), offsets.data(),
                   MPI_CHAR, MPI_COMM_WORLD);
    unpack(received.data(), received.size(), all);
    return all;
  }
#endif
  unpack(bytes.data(), bytes.size(), all);
  return all;
}

}  // namespace rstep::experiments
