# tests/<module>/ mirrors lib/weft/<module>/; tests/app runs the CLI end to end.
foreach(module core character scene model obstacle integrate collide response cache sim farm)
  add_subdirectory(${module})
endforeach()
add_subdirectory(app)
