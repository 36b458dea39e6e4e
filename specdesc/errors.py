"""The package's one exception type.

Every fault the library detects in its input (a missing or malformed mesh file, NaN coordinates,
out-of-range face indices, a request for more eigenvalues than a mesh has) raises
:class:`SpecdescError`, whose message names the source (file or mesh name) and the fault.
"""

from __future__ import annotations


class SpecdescError(Exception):
    """An error in specdesc's input or computation.

    Parameters
    ----------
    message : str
        What went wrong.
    source : str, optional
        The file or mesh the fault belongs to; it is prefixed to the message (``"<source>: <message>"``).

    Attributes
    ----------
    fault : str
        ``message`` as given, without the source.
    source : str or None
        ``source`` as given.

    Examples
    --------
    >>> e = SpecdescError("NaN in the vertex coordinates", "cat0.off")
    >>> print(e)
    cat0.off: NaN in the vertex coordinates
    >>> e.fault, e.source
    ('NaN in the vertex coordinates', 'cat0.off')

    It survives pickling (joblib workers send it back to the parent):

    >>> import pickle
    >>> str(pickle.loads(pickle.dumps(e)))
    'cat0.off: NaN in the vertex coordinates'
    """

    def __init__(self, message: str, source: str | None = None):
        self.source = source
        self.fault = message
        super().__init__(f"{source}: {message}" if source else message)

    def __reduce__(self):  # picklable across processes (joblib workers)
        return (type(self), (self.fault, self.source))
