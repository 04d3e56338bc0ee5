# Live speech recognition result, on /humans/voices/<id>/speech.
Header header
string incremental   # incremental recognition result
string final         # final recognised text
float64 confidence   # confidence of the final text, 0..1
string language      # IETF language code, e.g. 'en-GB'
