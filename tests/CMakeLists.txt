# tests/<module>/ mirrors lib/weft/<module>/; tests/app runs the CLI end to end.
foreach(module core character scene model integrate obstacle proximity collision response failsafe cache sim farm)
  add_subdirectory(${module})
endforeach()
add_subdirectory(app)
# No stage folder of lib/weft includes a later stage's header or links its target.
add_test(NAME Layers.NoBackEdge COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${PROJECT_SOURCE_DIR})
