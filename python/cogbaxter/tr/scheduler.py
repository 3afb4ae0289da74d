"""Resource arbitration between tasks: who runs inside a ``tel_atomic`` call, who waits.

A task may enter a ``tel_atomic`` call only when all the resources the call may use are
free and no other task has waited longer for one of them (reference manual, section 2.7).
The queue keeps, as the reference implementation does, a list of *running* tasks (each
inside a ``tel_atomic`` call, in the order they got in) and a FIFO queue of *waiting*
tasks, with the resources each holds or wants. A round of evaluation visits the running
tasks, then the waiting ones in queue order; a task may start running only when its
resources overlap none of those of the tasks visited before it in the round, so a task
never jumps the queue. A running task that leaves its call gives its resources up and joins
the back of the queue; it is retried at the end of the round.

Tasks that are in no ``tel_atomic`` call wait with no resources, which blocks nobody.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from cogbaxter.tr.terms import Term

ALL_RESOURCES = "all__"
"""The resource a ``tel_atomic`` call needs when the program declares no resource type."""

Overlap = Callable[[tuple[Term, ...], tuple[Term, ...]], bool]


def default_overlap(first: tuple[Term, ...], second: tuple[Term, ...]) -> bool:
    """The built-in overlap test: a shared resource. :data:`ALL_RESOURCES` is an ordinary
    resource here, as in the reference: every ``tel_atomic`` call of a program without a
    resource type needs it, so those calls exclude each other but not a task that holds
    nothing."""
    return any(resource in second for resource in first)


@dataclass
class ResourceQueue:
    """Running and waiting tasks with their resources.

    Attributes:
        running: tasks inside a ``tel_atomic`` call, in the order they got in.
        waiting: the FIFO queue of the other tasks.
        needs: resources each task holds (running) or wants (waiting).
        epoch: counts changes, so evaluations that read the resource state can tell when
            it moved on.
    """

    running: list[str] = field(default_factory=list)
    waiting: list[str] = field(default_factory=list)
    needs: dict[str, tuple[Term, ...]] = field(default_factory=dict)
    epoch: int = 0

    def copy(self) -> ResourceQueue:
        """An independent copy."""
        return ResourceQueue(list(self.running), list(self.waiting), dict(self.needs), self.epoch)

    def add(self, task: str) -> None:
        """A new task joins the back of the queue, needing nothing yet."""
        self.waiting.append(task)
        self.needs[task] = ()
        self.epoch += 1

    def remove(self, task: str) -> None:
        """A task ends: it leaves the queue and frees what it held."""
        if task in self.running:
            self.running.remove(task)
        if task in self.waiting:
            self.waiting.remove(task)
        self.needs.pop(task, None)
        self.epoch += 1

    def pending(self, task: str) -> bool:
        """Neither running nor waiting: it just left a call and will be queued again."""
        return task not in self.running and task not in self.waiting

    def requeue(self, task: str) -> None:
        """Puts a pending task at the back of the queue."""
        self.waiting.append(task)
        self.epoch += 1

    def can_run(
        self, task: str, resources: tuple[Term, ...], visited: list[str], overlap: Overlap
    ) -> bool:
        """Whether ``task`` may enter a call needing ``resources`` now.

        ``visited`` are the tasks already evaluated in this round (running ones and those
        ahead in the queue); their resources must not overlap. Records what the task needs.
        """
        if self.needs.get(task) != resources:
            self.needs[task] = resources
            self.epoch += 1
        if task in self.running:
            return True
        if task not in self.waiting:
            return False
        for other in visited:
            if other != task and overlap(self.needs.get(other, ()), resources):
                return False
        self.waiting.remove(task)
        self.running.append(task)
        self.epoch += 1
        return True

    def release(self, task: str) -> None:
        """``task`` left its ``tel_atomic`` call: it frees its resources. A running task
        becomes pending (queued again after this round's waiting tasks)."""
        changed = self.needs.get(task) != ()
        self.needs[task] = ()
        if task in self.running:
            self.running.remove(task)
            changed = True
        elif task not in self.waiting:
            self.waiting.append(task)
            changed = True
        if changed:
            self.epoch += 1

    def active(self) -> list[tuple[str, tuple[Term, ...]]]:
        """``(task, resources)`` of the running tasks."""
        return [(task, self.needs.get(task, ())) for task in self.running]

    def queued(self) -> list[tuple[str, tuple[Term, ...]]]:
        """``(task, resources)`` of the waiting tasks, in queue order."""
        return [(task, self.needs.get(task, ())) for task in self.waiting]
