#include "pipeline/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>

namespace fleetmap::pipeline {
namespace {

// The handler may only write(2) and _exit(2): the message is made before
// a signal comes, in one of two buffers, and published by a pointer swap.
constexpr size_t kMessageBytes = 1024;
char g_messages[2][kMessageBytes];
std::atomic<const char*> g_message{nullptr};
int g_next = 0;

void OnSignal(int signal) {
  const char* message = g_message.load();
  if (message) {
    ssize_t ignored = ::write(STDERR_FILENO, message, std::strlen(message));
    (void)ignored;
  }
  ::_exit(signal == SIGINT ? kExitInterrupted : kExitTerminated);
}

}  // namespace

void SetInterruptStage(const std::string& stage, const std::string& resume) {
  char* buffer = g_messages[g_next];
  g_next = 1 - g_next;
  std::snprintf(buffer, kMessageBytes,
                "\nerror: interrupted at %s; what came before it is complete: %s\n",
                stage.c_str(), resume.c_str());
  g_message.store(buffer);
}

void InstallInterruptHandlers() {
  SetInterruptStage("start", "nothing was written yet");
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace fleetmap::pipeline
