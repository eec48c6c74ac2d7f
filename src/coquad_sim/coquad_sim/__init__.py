"""Plant simulator of N quadrotors rigidly holding a payload; owns /clock."""
