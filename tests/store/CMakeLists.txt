# tests for cmaps::store
