// What each worker of this rank (and, on rank 0, of every rank) is running,
// kept as preformatted lines so that a signal handler can print them: a rank
// that dies (a crash, an abort) names its cases before it goes, and rank 0,
// stopped by the launcher because another rank died, names what every rank
// was running. The handler only calls write(2), which is async-signal-safe.
#pragma once

#include <cstddef>
#include <string>

namespace frictionlab::parallel::in_flight {

// Makes room for this many workers (before install; never shrinks).
void reserve(std::size_t workers);
void set(std::size_t worker, const std::string& line);
void clear(std::size_t worker);
// Installs the handlers: on every rank SIGSEGV, SIGBUS, SIGFPE, SIGILL and
// SIGABRT; with stopped_by_launcher also SIGTERM, SIGINT and SIGHUP, which
// then pass on to the handler they replace (the one that removes unfinished
// output files).
void install(int rank, bool stopped_by_launcher);

}  // namespace frictionlab::parallel::in_flight
