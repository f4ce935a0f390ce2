# The bench preset's -O3 -march=native; the directory's own CMAKE_CXX_FLAGS* are cleared.
set(CMAKE_CXX_FLAGS "")
set(CMAKE_CXX_FLAGS_RELEASE "")
set(CMAKE_CXX_FLAGS_DEBUG "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "")
set(CMAKE_CXX_FLAGS_MINSIZEREL "")
loco_peers_variant(native "-O3 -DNDEBUG -march=native -Wno-maybe-uninitialized")
