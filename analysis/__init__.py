"""analysis: loop analysis, reports and (later) tuning built on fotf and uam."""
