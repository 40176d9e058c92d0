# No overview pictures (the default of graphs/handover_tof_wam.yaml; overview=pictures writes them).
description: handover - no overview camera
