"""What a user runs: the command line (:mod:`~garsa_ompl.app.cli`), the offline report page
(:mod:`~garsa_ompl.app.report`) and the pictures (:mod:`~garsa_ompl.app.plot`). Nothing in the
library imports this stage."""
