# tests/multibody: the chain regression suite (being written).
