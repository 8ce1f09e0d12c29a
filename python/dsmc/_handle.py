"""The lifetime of a C object held by a Python object: freed by close(),
at the end of a with block, or when collected; refused once closed."""


class Handle:
    _ptr = None
    _kind = "object"  # for messages: "the sim is closed"

    def _free(self, ptr):  # the C destructor, e.g. dsmc_sim_free
        raise NotImplementedError

    def _handle(self):
        if not self._ptr:
            raise ValueError("the %s is closed" % self._kind)
        return self._ptr

    def close(self):
        """Frees the C object now; later calls are refused with ValueError."""
        if self._ptr:
            ptr, self._ptr = self._ptr, None
            self._free(ptr)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()
