# tests for cmaps::eval
