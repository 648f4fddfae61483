// SPDX-License-Identifier: MIT
// Deliberately uses the heap: built only by the gate_no_heap_link_check test, which expects the
// link to FAIL (undefined __wrap_malloc / __wrap__Znwj), proving the no-heap check bites.
#include <cstdlib>

extern "C" int airdock_main() {
  void* p = std::malloc(16);
  int* q = new int(3);
  const int r = (p != nullptr ? 1 : 0) + *q;
  std::free(p);
  delete q;
  return r;
}
