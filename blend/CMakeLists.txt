# blend: the base-face model format and the blending core (geometry, texture rules, wrinkle
# templates, visemes over time, preview rendering).
facecap_layer(blend
  SOURCES
    src/expressions.cpp
  DEPENDS
    facecap::core
)
