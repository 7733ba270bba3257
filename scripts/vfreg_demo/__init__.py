"""vfreg's end-to-end demo and its report (python3 -m vfreg_demo --help)."""
