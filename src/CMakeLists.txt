# filled in by the tool commit
