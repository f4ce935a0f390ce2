# -O2 for the compiler's default (generic x86-64) target; the directory's own CMAKE_CXX_FLAGS* are cleared.
set(CMAKE_CXX_FLAGS "")
set(CMAKE_CXX_FLAGS_RELEASE "")
set(CMAKE_CXX_FLAGS_DEBUG "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "")
set(CMAKE_CXX_FLAGS_MINSIZEREL "")
loco_peers_variant(o2 "-O2 -DNDEBUG -Wno-maybe-uninitialized")
