# Several markers at once.

Marker[] markers
