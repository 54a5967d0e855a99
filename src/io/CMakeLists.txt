# Every reader and writer in this folder (one .cpp per file format or concern).
file(GLOB CHARMIX_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(charmix PRIVATE ${CHARMIX_IO_SOURCES})
