"""Fleet accessibility studies: which ship classes reach which places, by which route, and
what limits the rest; one task per (chart set, class), in process or on Dask
(:func:`run_study`). The same engine runs batches of randomised encounters
(:mod:`~garsa_ompl.fleet.montecarlo`)."""

from .access import AccessRow, access_rows
from .study import StudyMap, Task, TaskResult, make_tasks, run_study, run_task

__all__ = ["AccessRow", "StudyMap", "Task", "TaskResult", "access_rows", "make_tasks",
           "run_study", "run_task"]
