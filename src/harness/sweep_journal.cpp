#include "sweep_journal.hpp"

#include <filesystem>
#include <sstream>
#include <utility>

#include "frictionlab/parameters.hpp"

namespace frictionlab {

std::string sweep_fingerprint(const std::vector<SweepCase>& cases, const ReferenceCache& cache) {
  std::string identity;
  for (const SweepCase& c : cases)
    identity += cache.key_of(c.spec) + '|' + c.spec.method + '|' + c.method_setting + '|' + c.accuracy_setting + '\n';
  std::ostringstream s;
  s << "frictionlab sweep journal " << std::hex << fnv1a(identity) << std::dec << ' ' << cases.size() << " cases";
  return s.str();
}

SweepRow row_written_elsewhere(const SweepCase& sweep_case, RunStatus status, std::string csv_line, int rank) {
  SweepRow row;
  row.sweep_case = sweep_case;
  row.status = status;
  row.csv_line = std::move(csv_line);
  row.rank = rank;
  return row;
}

namespace {

bool status_named(const std::string& text, RunStatus& status) {
  for (RunStatus s : {RunStatus::ok, RunStatus::unstable, RunStatus::chattering, RunStatus::solver_failure,
                      RunStatus::reference_failure, RunStatus::not_applicable})
    if (text == to_string(s)) return status = s, true;
  return false;
}

}  // namespace

SweepJournal::SweepJournal(const std::string& path, const std::vector<SweepCase>& cases, const ReferenceCache& cache,
                           bool resume, std::vector<SweepRow>& rows, std::vector<char>& done)
    : path_(path) {
  const std::string header = sweep_fingerprint(cases, cache);
  bool appending = false;
  if (resume) {
    std::ifstream in(path);
    std::string first;
    if (in && std::getline(in, first)) {
      if (first != header)
        throw InputError("--resume: '" + path + "' is the journal of another sweep (other cases or settings: '" +
                         first + "', this one is '" + header + "'); run without --resume to start again");
      // Lines "index<TAB>status<TAB>CSV line". A line cut short by the
      // interruption (the last one, without its newline) is dropped, and cut
      // off the file so that the rows appended next start on a line of their
      // own; its case is run again.
      std::streamoff complete = in.tellg();
      for (std::string line; std::getline(in, line);) {
        if (in.eof()) break;
        complete = in.tellg();
        const std::size_t tab = line.find('\t'), second_tab = line.find('\t', tab + 1);
        if (tab == std::string::npos || tab == 0 || second_tab == std::string::npos) continue;
        char* end = nullptr;
        const unsigned long index = std::strtoul(line.c_str(), &end, 10);
        RunStatus status;
        if (end != line.c_str() + tab || index >= cases.size() || done[index] ||
            !status_named(line.substr(tab + 1, second_tab - tab - 1), status))
          continue;
        rows[index] = row_written_elsewhere(cases[index], status, line.substr(second_tab + 1), -1);
        done[index] = 1;
        ++resumed_;
      }
      appending = true;
      in.close();
      std::error_code ec;
      std::filesystem::resize_file(path, static_cast<std::uintmax_t>(complete), ec);
      if (ec) throw InputError("--resume: cannot trim the journal '" + path + "': " + ec.message());
    }
  }
  out_.open(path, appending ? std::ios::app : std::ios::trunc);
  if (!out_) throw InputError("sweep journal: cannot write '" + path + "'");
  if (!appending) out_ << header << '\n' << std::flush;
}

void SweepJournal::append(std::size_t index, const SweepRow& row) {
  std::ostringstream line;
  write_sweep_csv_row(line, row);
  out_ << index << '\t' << to_string(row.status) << '\t' << line.str() << std::flush;  // the line ends with its newline
}

}  // namespace frictionlab
