// curbsided: the Curbside inference service (service/README.md).
//   curbsided --model model/default --profile deploy/profiles/loopback.xml
// Signals: SIGTERM/SIGINT drain and stop (exit 0); SIGHUP reloads the configured model
// directory. Control topic `curbside/control` (ControlRequest RELOAD) reloads any directory.
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <ctime>

#include "curbside/service/service.hpp"
#include "curbside/service/service_config.hpp"

int main(int argc, char** argv) {
  // Block the signals in every thread (the DDS and worker threads inherit the mask); the main
  // thread receives them synchronously with sigtimedwait, so no work happens in a handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  curbside::service::LoadOutcome outcome;
  auto config = curbside::service::load_service_config(argc, argv, &outcome);
  if (!config) {
    std::fprintf(outcome.exit_code == 0 ? stdout : stderr, "%s\n", outcome.message.c_str());
    return outcome.exit_code;
  }
  auto service = curbside::service::Service::create(*config);
  if (!service) {
    std::fprintf(stderr, "curbsided: %s\n", service.status().to_string().c_str());
    return 1;
  }
  (*service)->start();
  std::fprintf(stderr, "curbsided: READY\n");
  std::fflush(stderr);

  const timespec poll{0, 100 * 1000 * 1000};
  while (true) {
    const int sig = sigtimedwait(&signals, nullptr, &poll);
    if (sig == SIGTERM || sig == SIGINT) break;
    if (sig == SIGHUP) (void)(*service)->request_reload("");
    (*service)->poll_control();
  }
  std::fprintf(stderr, "curbsided: draining\n");
  (*service)->shutdown();
  std::fprintf(stderr, "curbsided: STOPPED\n");
  return 0;
}
