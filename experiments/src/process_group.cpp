// The processes of a campaign (process_group.hpp): MPI when built with it and started by
// mpirun, this process alone otherwise.
#include "rstep/experiments/process_group.hpp"

#include <cstdint>
#include <cstdio>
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

std::string exactText(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", value);
  return buffer;
}

std::string errorRecord(const Error& e) {
  std::string record(1, '!');
  record += joinFields({e.parameter, e.value, e.allowed}, '\x1f');
  return record;
}

std::optional<Error> recordError(const std::string& record) {
  if (record.empty() || record[0] != '!') return std::nullopt;
  const std::vector<std::string> f = splitFields(record.substr(1), '\x1f');
  if (f.size() != 3) return Error{"record", record.substr(1), "(a malformed error record)"};
  return Error{f[0], f[1], f[2]};
}

std::string joinFields(const std::vector<std::string>& fields, char separator) {
  std::string text;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) text += separator;
    text += fields[i];
  }
  return text;
}

std::vector<std::string> splitFields(const std::string& record, char separator) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  for (;;) {
    const std::size_t end = record.find(separator, at);
    fields.push_back(record.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) return fields;
    at = end + 1;
  }
}

}  // namespace rstep::experiments
