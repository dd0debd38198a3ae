# The library's layers, one folder per target; each folder's sources.cmake lists its sources, which
# the WebAssembly build (web/CMakeLists.txt) reuses. A layer links only the layers below it:
#   core <- design, sim, io <- spec (all three) <- export <- inshape (the umbrella);  spec <- identify
add_subdirectory(core)
add_subdirectory(design)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(spec)
add_subdirectory(export)
add_subdirectory(inshape)
add_subdirectory(identify)
add_subdirectory(study)  # issue 23: the placement study (inshape::study)
