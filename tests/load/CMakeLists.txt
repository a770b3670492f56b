# The load generator's parts (loopback check, histogram, options, --tls-ca), and the CI load
# test: cmaps-load spawns a real cmaps-server on loopback, builds a small generated
# collection over RPC, runs every scenario from 8 clients for 20 s with a rebuild
# (version swap) half way, checks every answer against the library (--verify) and
# fails on any error (about 30 s in all on a loaded 2-core machine). It gates on
# correctness only, never on speed; the report is printed and left in
# build/load/load_test.json.
cmaps_cc_test(NAME load_client_test SRCS load_client_test.cc
  DEPS cmaps::load_client cmaps::testing)

add_test(NAME load_test
  COMMAND cmaps-load --spawn-server --verify --clients 8 --shapes 4 --min-vertices 1000
          --max-vertices 1200 --dense-pairs 1 --warmup 3 --duration 20 --swap-at 10
          --json ${CMAKE_BINARY_DIR}/load/load_test.json)
set_tests_properties(load_test PROPERTIES TIMEOUT 900)
