// The stand-in Kortex session: a connected BaseCyclic client in low-level torque mode,
// handed to the documented loop.
#include <cstdio>

#include "BaseCyclicClientRpc.h"

void torque_loop(Kinova::Api::BaseCyclic::BaseCyclicClient &base_cyclic);

int main() try {
  Kinova::Api::BaseCyclic::BaseCyclicClient base_cyclic;
  torque_loop(base_cyclic);
  std::printf("kortex stand-in: %ld cycles\n", base_cyclic.cycles());
  return 0;
} catch (const std::exception &e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
