// A shuttled for the end-to-end benchmarks: started on 127.0.0.1:0 with a
// run database, its port read from its first line ("shuttled listening on
// host:port"); its stderr goes to /dev/null.
#pragma once

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace shuttle::testing {

struct BenchServer {
  pid_t pid = -1;
  int port = 0;  // 0: it did not start
};

inline BenchServer StartBenchServer(const std::string& shuttled, const std::string& run_db) {
  int out[2];
  BenchServer server;
  if (pipe(out) != 0) return server;
  server.pid = fork();
  if (server.pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDERR_FILENO);
    close(out[0]);
    close(out[1]);
    execl(shuttled.c_str(), shuttled.c_str(), "--listen", "127.0.0.1:0", "--run-db", run_db.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  FILE* stream = fdopen(out[0], "r");
  char line[256];
  while (stream != nullptr && std::fgets(line, sizeof line, stream) != nullptr) {
    const char* colon = std::strrchr(line, ':');
    if (std::strncmp(line, "shuttled listening on", 21) == 0 && colon != nullptr) {
      server.port = std::atoi(colon + 1);
      break;
    }
  }
  if (stream != nullptr) std::fclose(stream);  // it writes nothing more to stdout
  return server;
}

}  // namespace shuttle::testing
